#include "version.hpp"

namespace chutepost {
std::string_view version() {
  return "0.1.0";
}
} // namespace chutepost
