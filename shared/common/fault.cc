#include "shared/common/fault.h"

#include <cstdio>

namespace sortie {

std::string Describe(const Fault& fault) {
  char value[64];
  std::snprintf(value, sizeof value, " (value %.9g)", fault.value);
  return std::string(fault.field) + " " + std::string(fault.problem) + value;
}

}  // namespace sortie
