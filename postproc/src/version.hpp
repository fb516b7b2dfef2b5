#pragma once
#include <string_view>

namespace chutepost {
std::string_view version();
}
