#include "slam/render/mesh_builders.h"

#include <cmath>
#include <functional>
#include <string>

#include "slam/core/error.h"

namespace tessera::render {

namespace {

using core::ParameterError;
using core::Vec3;

constexpr double kPi = 3.14159265358979323846;

void requirePositive(double value, const char* what) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw ParameterError(std::string("render mesh builder: ") + what + " must be > 0, got " +
                         std::to_string(value));
  }
}

Eigen::Vector3f toFloat(const Vec3& v) { return v.cast<float>(); }

// Appends one rectangle: centre c, unit axes along the texture's right (axis_u) and up (axis_v),
// half extents. Its normal is axis_u x axis_v and its corners run counter-clockwise around it.
void addFace(Mesh& mesh, const Vec3& c, const Vec3& axis_u, const Vec3& axis_v, double half_u,
             double half_v, std::uint16_t surface_id, double texture_size_m) {
  const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
  const Vec3 normal = axis_u.cross(axis_v);
  const double su[4] = {-1, 1, 1, -1};
  const double sv[4] = {-1, -1, 1, 1};
  for (int k = 0; k < 4; ++k) {
    mesh.vertices.push_back(toFloat(c + su[k] * half_u * axis_u + sv[k] * half_v * axis_v));
    mesh.normals.push_back(toFloat(normal));
    // Metres from the face's top-left corner: u right, v down (the image convention of uvs).
    mesh.uvs.emplace_back(static_cast<float>((su[k] + 1.0) * half_u / texture_size_m),
                          static_cast<float>((1.0 - sv[k]) * half_v / texture_size_m));
  }
  mesh.triangles.push_back({base, base + 1, base + 2});
  mesh.triangles.push_back({base, base + 2, base + 3});
  mesh.surface_ids.push_back(surface_id);
  mesh.surface_ids.push_back(surface_id);
}

// A (rows + 1) x (segments + 1) vertex grid closed around the z axis (the seam column is
// duplicated so the uvs can run continuously), rows from the top (+z) down. `sample(i, j)` fills
// position, normal and uv of grid point (i, j). Zero-area triangles at the poles are dropped.
struct GridPoint {
  Vec3 position;
  Vec3 normal;
  Eigen::Vector2d uv;
};

Mesh revolvedGrid(int rows, int segments, const std::function<GridPoint(int, int)>& sample) {
  Mesh mesh;
  const int cols = segments + 1;
  for (int i = 0; i <= rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      const GridPoint p = sample(i, j);
      mesh.vertices.push_back(toFloat(p.position));
      mesh.normals.push_back(toFloat(p.normal.normalized()));
      mesh.uvs.push_back(p.uv.cast<float>());
    }
  }
  const auto index = [cols](int i, int j) { return static_cast<std::uint32_t>(i * cols + j); };
  const auto add = [&mesh](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    const Eigen::Vector3f& pa = mesh.vertices[a];
    const float area2 = (mesh.vertices[b] - pa).cross(mesh.vertices[c] - pa).squaredNorm();
    if (area2 > 1e-20f) mesh.triangles.push_back({a, b, c});
  };
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < segments; ++j) {
      // Seen from outside with +z up, j grows to the right and i downwards: (A, D, C) and
      // (A, C, B) are counter-clockwise.
      const std::uint32_t a = index(i, j), b = index(i, j + 1);
      const std::uint32_t c = index(i + 1, j + 1), d = index(i + 1, j);
      add(a, d, c);
      add(a, c, b);
    }
  }
  mesh.surface_ids.assign(mesh.triangles.size(), 0);  // non-planar
  return mesh;
}

}  // namespace

Mesh makeQuad(double size_x, double size_y, std::uint16_t surface_id, double texture_size_m) {
  requirePositive(size_x, "quad size_x");
  requirePositive(size_y, "quad size_y");
  requirePositive(texture_size_m, "texture_size_m");
  Mesh mesh;
  addFace(mesh, Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), size_x / 2, size_y / 2, surface_id,
          texture_size_m);
  return mesh;
}

Mesh makeBox(const Vec3& size, std::uint16_t first_surface_id, double texture_size_m, bool inward) {
  requirePositive(size.x(), "box size x");
  requirePositive(size.y(), "box size y");
  requirePositive(size.z(), "box size z");
  requirePositive(texture_size_m, "texture_size_m");
  if (first_surface_id == 0 || first_surface_id > 65530) {
    throw ParameterError("render::makeBox: first_surface_id must be in [1, 65530], got " +
                         std::to_string(first_surface_id));
  }
  const Vec3 h = size / 2;
  const Vec3 X = Vec3::UnitX(), Y = Vec3::UnitY(), Z = Vec3::UnitZ();
  struct Face {
    Vec3 centre, axis_u, axis_v;
    double half_u, half_v;
  };
  // axis_u x axis_v is the outward normal; on the side faces the texture's up is +z.
  const Face faces[6] = {
      {h.x() * X, Y, Z, h.y(), h.z()},    // +x
      {-h.x() * X, -Y, Z, h.y(), h.z()},  // -x
      {h.y() * Y, -X, Z, h.x(), h.z()},   // +y
      {-h.y() * Y, X, Z, h.x(), h.z()},   // -y
      {h.z() * Z, X, Y, h.x(), h.y()},    // +z
      {-h.z() * Z, -X, Y, h.x(), h.y()},  // -z
  };
  Mesh mesh;
  for (int k = 0; k < 6; ++k) {
    const Face& f = faces[k];
    // Mirroring the u axis turns the normal inwards and keeps the texture unmirrored as seen
    // from inside.
    addFace(mesh, f.centre, inward ? Vec3(-f.axis_u) : f.axis_u, f.axis_v, f.half_u, f.half_v,
            static_cast<std::uint16_t>(first_surface_id + k), texture_size_m);
  }
  return mesh;
}

Mesh makeCapsule(double radius, double total_length, int segments, int rings,
                 double texture_size_m) {
  requirePositive(radius, "capsule radius");
  requirePositive(texture_size_m, "texture_size_m");
  if (!std::isfinite(total_length) || total_length < 2.0 * radius) {
    throw ParameterError("render::makeCapsule: total_length must be >= 2 radius (" +
                         std::to_string(2.0 * radius) + "), got " + std::to_string(total_length));
  }
  if (segments < 3 || rings < 1) {
    throw ParameterError("render::makeCapsule: need segments >= 3 and rings >= 1");
  }
  const double half_cylinder = total_length / 2 - radius;
  // Profile rows: rings + 1 on the top hemisphere (pole to equator), then rings + 1 on the bottom
  // (equator to pole); the two equator rows bound the cylinder.
  const int rows = 2 * rings + 1;
  const auto polar = [rings](int i) {  // polar angle from +z of row i, and which cap
    return i <= rings ? (kPi / 2) * i / rings : (kPi / 2) * (1.0 + double(i - rings - 1) / rings);
  };
  const double quarter_arc = radius * kPi / 2;
  return revolvedGrid(rows, segments, [&](int i, int j) {
    const double phi = polar(i);
    const double theta = 2 * kPi * j / segments;
    const Vec3 n(std::sin(phi) * std::cos(theta), std::sin(phi) * std::sin(theta), std::cos(phi));
    const double z_centre = i <= rings ? half_cylinder : -half_cylinder;
    // Arc length from the top pole down the surface, for v.
    const double s =
        i <= rings ? radius * phi : quarter_arc + 2 * half_cylinder + radius * (phi - kPi / 2);
    GridPoint p;
    p.position = radius * n + Vec3(0, 0, z_centre);
    p.normal = n;
    p.uv = Eigen::Vector2d(theta * radius / texture_size_m, s / texture_size_m);
    return p;
  });
}

Mesh makeEllipsoid(const Vec3& semi_axes, int segments, int rings, double texture_size_m) {
  requirePositive(semi_axes.x(), "ellipsoid semi-axis x");
  requirePositive(semi_axes.y(), "ellipsoid semi-axis y");
  requirePositive(semi_axes.z(), "ellipsoid semi-axis z");
  requirePositive(texture_size_m, "texture_size_m");
  if (segments < 3 || rings < 2) {
    throw ParameterError("render::makeEllipsoid: need segments >= 3 and rings >= 2");
  }
  const Vec3& a = semi_axes;
  const double mean_equator = (a.x() + a.y()) / 2;
  const double mean_meridian = (mean_equator + a.z()) / 2;
  return revolvedGrid(rings, segments, [&](int i, int j) {
    const double phi = kPi * i / rings;
    const double theta = 2 * kPi * j / segments;
    const Vec3 unit(std::sin(phi) * std::cos(theta), std::sin(phi) * std::sin(theta),
                    std::cos(phi));
    GridPoint p;
    p.position = a.cwiseProduct(unit);
    // Gradient of x^2/a^2 + y^2/b^2 + z^2/c^2: the true normal, not the sphere's.
    p.normal = unit.cwiseQuotient(a);
    // Approximate arc lengths (exact for a sphere): texture scale only needs to be plausible.
    p.uv = Eigen::Vector2d(theta * mean_equator / texture_size_m,
                           phi * mean_meridian / texture_size_m);
    return p;
  });
}

}  // namespace tessera::render
