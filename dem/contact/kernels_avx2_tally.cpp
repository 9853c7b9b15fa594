// The force kernels of every contact-law composition on the avx2 path (dem/isa.hpp), with the dissipation tally.
#include "dem/contact/compose.hpp"

namespace augur::dem::detail {
template bool compose<isa::Path::avx2, true>(const ContactModelSpec&, ContactKernels&);
}  // namespace augur::dem::detail
