// The force kernels of every contact-law composition on the baseline path (dem/isa.hpp), without the dissipation tally.
#include "dem/contact/compose.hpp"

namespace augur::dem::detail {
template bool compose<isa::Path::baseline, false>(const ContactModelSpec&, ContactKernels&);
}  // namespace augur::dem::detail
