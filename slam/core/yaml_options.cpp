#include "slam/core/yaml_options.h"

namespace tessera::core {

YAML::Node loadYamlMap(const std::string& path, const std::string& what) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError(path, std::string("cannot read YAML: ") + e.what());
  }
  if (!root.IsNull() && !root.IsMap()) {
    throw InputError(path, "expected a map of " + what + " fields");
  }
  return root;
}

}  // namespace tessera::core
