#pragma once
// The preset files under data/ as compiled in (CMakeLists.txt), by their path below data/:
// "scenes/urban.json", "sensors/navtech-cts350x.json".
#include <map>
#include <string>

namespace liraco {

const std::map<std::string, std::string>& embedded_presets();

}  // namespace liraco
