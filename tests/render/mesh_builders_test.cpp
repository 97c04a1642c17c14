#include "slam/render/mesh_builders.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "slam/core/error.h"

namespace tessera::render {
namespace {

Eigen::Vector3f faceNormal(const Mesh& m, std::size_t t) {
  const auto& tri = m.triangles[t];
  const Eigen::Vector3f& a = m.vertices[tri[0]];
  return (m.vertices[tri[1]] - a).cross(m.vertices[tri[2]] - a).normalized();
}

Eigen::Vector3f centroid(const Mesh& m, std::size_t t) {
  const auto& tri = m.triangles[t];
  return (m.vertices[tri[0]] + m.vertices[tri[1]] + m.vertices[tri[2]]) / 3.0f;
}

TEST(MakeQuad, IsARectangleFacingPlusZWithMetricUvs) {
  const Mesh m = makeQuad(2.0, 0.5, 7, 0.25);
  EXPECT_NO_THROW(m.validate());
  ASSERT_EQ(m.vertices.size(), 4u);
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.surface_ids, std::vector<std::uint16_t>({7, 7}));
  for (std::size_t t = 0; t < 2; ++t) {
    EXPECT_TRUE(faceNormal(m, t).isApprox(Eigen::Vector3f::UnitZ()));
  }
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector3f& p = m.vertices[i];
    EXPECT_FLOAT_EQ(std::abs(p.x()), 1.0f);
    EXPECT_FLOAT_EQ(std::abs(p.y()), 0.25f);
    EXPECT_FLOAT_EQ(p.z(), 0.0f);
    // u = metres from the left edge / 0.25, v = metres down from the top edge / 0.25.
    EXPECT_FLOAT_EQ(m.uvs[i].x(), (p.x() + 1.0f) / 0.25f);
    EXPECT_FLOAT_EQ(m.uvs[i].y(), (0.25f - p.y()) / 0.25f);
    EXPECT_TRUE(m.normals[i].isApprox(Eigen::Vector3f::UnitZ()));
  }
}

TEST(MakeBox, SixFacesWithTheirOwnIdsAndOutwardWinding) {
  const core::Vec3 size(1.0, 0.8, 0.6);
  const Mesh m = makeBox(size, 10, 0.5);
  EXPECT_NO_THROW(m.validate());
  ASSERT_EQ(m.vertices.size(), 24u);
  ASSERT_EQ(m.triangles.size(), 12u);
  const Eigen::Vector3f expected_normal[6] = {Eigen::Vector3f::UnitX(), -Eigen::Vector3f::UnitX(),
                                              Eigen::Vector3f::UnitY(), -Eigen::Vector3f::UnitY(),
                                              Eigen::Vector3f::UnitZ(), -Eigen::Vector3f::UnitZ()};
  for (std::size_t t = 0; t < 12; ++t) {
    const int face = static_cast<int>(t / 2);
    EXPECT_EQ(m.surface_ids[t], 10 + face);
    const Eigen::Vector3f n = faceNormal(m, t);
    EXPECT_TRUE(n.isApprox(expected_normal[face])) << "triangle " << t;
    for (std::uint32_t idx : m.triangles[t]) EXPECT_TRUE(m.normals[idx].isApprox(n));
    // All vertices of a face lie on its plane at half the box size.
    const Eigen::Vector3f half = (size / 2).cast<float>();
    for (std::uint32_t idx : m.triangles[t]) {
      EXPECT_FLOAT_EQ(m.vertices[idx].dot(n), half.dot(n.cwiseAbs()));
    }
  }
  // Metric uvs: the +x face is 0.8 m wide and 0.6 m high, tiled every 0.5 m.
  float u_max = 0, v_max = 0;
  for (int k = 0; k < 4; ++k) {
    u_max = std::max(u_max, m.uvs[k].x());
    v_max = std::max(v_max, m.uvs[k].y());
  }
  EXPECT_FLOAT_EQ(u_max, 1.6f);
  EXPECT_FLOAT_EQ(v_max, 1.2f);
}

TEST(MakeBox, InwardFlipsEveryNormal) {
  const Mesh out = makeBox(core::Vec3(6, 5, 3), 1);
  const Mesh in = makeBox(core::Vec3(6, 5, 3), 1, 1.0, true);
  ASSERT_EQ(in.triangles.size(), out.triangles.size());
  for (std::size_t t = 0; t < in.triangles.size(); ++t) {
    EXPECT_TRUE(faceNormal(in, t).isApprox(-faceNormal(out, t)));
    EXPECT_LT(faceNormal(in, t).dot(centroid(in, t)), 0.0f);  // points to the centre
    EXPECT_EQ(in.surface_ids[t], out.surface_ids[t]);
  }
}

TEST(MakeBox, RejectsBadParameters) {
  EXPECT_THROW(makeBox(core::Vec3(1, 0, 1), 1), core::ParameterError);
  EXPECT_THROW(makeBox(core::Vec3(1, 1, 1), 0), core::ParameterError);  // 0 means non-planar
  EXPECT_THROW(makeBox(core::Vec3(1, 1, 1), 65531), core::ParameterError);
  EXPECT_THROW(makeQuad(1, 1, 1, 0.0), core::ParameterError);
}

TEST(MakeCapsule, SurfaceIsAtRadiusFromTheAxisSegment) {
  const double r = 0.25, length = 1.7;
  const Mesh m = makeCapsule(r, length, 24, 6);
  EXPECT_NO_THROW(m.validate());
  const float half_cylinder = static_cast<float>(length / 2 - r);
  float z_min = 1e9f, z_max = -1e9f;
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const Eigen::Vector3f& p = m.vertices[i];
    const float z_axis = std::clamp(p.z(), -half_cylinder, half_cylinder);
    const Eigen::Vector3f radial = p - Eigen::Vector3f(0, 0, z_axis);
    EXPECT_NEAR(radial.norm(), r, 1e-6);
    EXPECT_NEAR(m.normals[i].dot(radial.normalized()), 1.0f, 1e-5);
    z_min = std::min(z_min, p.z());
    z_max = std::max(z_max, p.z());
  }
  EXPECT_FLOAT_EQ(z_min, -0.85f);
  EXPECT_FLOAT_EQ(z_max, 0.85f);
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    EXPECT_EQ(m.surface_ids[t], 0);  // non-planar
    // Counter-clockwise seen from outside: the geometric normal agrees with the vertex normals.
    const Eigen::Vector3f n = faceNormal(m, t);
    for (std::uint32_t idx : m.triangles[t]) EXPECT_GT(n.dot(m.normals[idx]), 0.5f);
  }
  EXPECT_THROW(makeCapsule(0.3, 0.5), core::ParameterError);  // shorter than its two caps
  EXPECT_THROW(makeCapsule(0.3, 1.0, 2, 4), core::ParameterError);
}

TEST(MakeEllipsoid, VerticesSatisfyTheImplicitEquation) {
  const core::Vec3 a(0.3, 0.2, 0.9);
  const Mesh m = makeEllipsoid(a, 20, 10);
  EXPECT_NO_THROW(m.validate());
  const Eigen::Vector3f af = a.cast<float>();
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const Eigen::Vector3f q = m.vertices[i].cwiseQuotient(af);
    EXPECT_NEAR(q.squaredNorm(), 1.0f, 1e-5);
    // The normal is the gradient of the implicit function.
    const Eigen::Vector3f grad = q.cwiseQuotient(af).normalized();
    EXPECT_NEAR(m.normals[i].dot(grad), 1.0f, 1e-5);
  }
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    EXPECT_EQ(m.surface_ids[t], 0);
    EXPECT_GT(faceNormal(m, t).dot(centroid(m, t)), 0.0f);  // outward
  }
}

TEST(MeshValidate, NamesTheInconsistency) {
  Mesh m = makeQuad(1, 1, 1);
  m.triangles.push_back({0, 1, 9});
  EXPECT_THROW(m.validate(), core::ParameterError);
  m = makeQuad(1, 1, 1);
  m.surface_ids.pop_back();
  EXPECT_THROW(m.validate(), core::ParameterError);
  m = makeQuad(1, 1, 1);
  m.texture = cv::Mat(4, 4, CV_8UC1, cv::Scalar(0));
  EXPECT_THROW(m.validate(), core::ParameterError);
  m = makeQuad(1, 1, 1);
  m.texture = cv::Mat(4, 4, CV_8UC3, cv::Scalar(0, 0, 0));
  m.uvs.clear();
  EXPECT_THROW(m.validate(), core::ParameterError);
  m = makeQuad(1, 1, 1);
  m.vertices[2].x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(m.validate(), core::ParameterError);
}

}  // namespace
}  // namespace tessera::render
