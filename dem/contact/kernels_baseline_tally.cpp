// The force kernels of every contact-law composition on the baseline path (dem/isa.hpp), with the dissipation tally.
#include "dem/contact/compose.hpp"

namespace augur::dem::detail {
template bool compose<isa::Path::baseline, true>(const ContactModelSpec&, ContactKernels&);
}  // namespace augur::dem::detail
