#include "slam/system/variant.h"

#include "slam/core/error.h"

namespace tessera::system {

namespace {
struct Entry {
  Variant v;
  const char* name;
};
constexpr Entry kEntries[] = {
    {Variant::kOurs, "ours"},
    {Variant::kOursPrior, "ours-prior"},
    {Variant::kPriorOnly, "prior-only"},
    {Variant::kDenseStatic, "dense-static"},
    {Variant::kSfLike, "sf-like"},
    {Variant::kOpenCvRgbd, "opencv-rgbd"},
    {Variant::kOpenCvRgbdIcp, "opencv-rgbdicp"},
};
}  // namespace

std::string variantName(Variant v) {
  for (const Entry& e : kEntries) {
    if (e.v == v) return e.name;
  }
  return "unknown";
}

const std::vector<std::string>& variantNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Entry& e : kEntries) n.emplace_back(e.name);
    return n;
  }();
  return names;
}

Variant parseVariant(const std::string& name) {
  for (const Entry& e : kEntries) {
    if (name == e.name) return e.v;
  }
  std::string list;
  for (const std::string& n : variantNames()) list += (list.empty() ? "" : ", ") + n;
  throw core::ParameterError("unknown variant '" + name + "' (valid: " + list + ")");
}

bool variantNeedsPrior(Variant v) { return v == Variant::kOursPrior || v == Variant::kPriorOnly; }

bool variantSegments(Variant v) {
  return v == Variant::kOurs || v == Variant::kOursPrior || v == Variant::kSfLike;
}

bool variantUsesMultimotion(Variant v) { return v == Variant::kOurs || v == Variant::kOursPrior; }

bool variantUsesDenseSolver(Variant v) {
  return v == Variant::kOurs || v == Variant::kOursPrior || v == Variant::kDenseStatic ||
         v == Variant::kSfLike;
}

}  // namespace tessera::system
