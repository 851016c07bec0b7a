#include <sinew/render/camera.hpp>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace sinew::render {
namespace {

TEST(Camera, FrameBoxKeepsEveryCornerInsideTheImage)
{
    const Vec3 lo(-0.2, 0.5, 3), hi(1.8, 0.7, 3.1);
    for (double aspect : {16.0 / 9, 1.0, 0.5})
        for (const Vec3& direction : {Vec3(0, 0, 1), Vec3(1, 0.5, 0.2), Vec3(-1, 2, -1)}) {
            const Camera camera = frame_box(lo, hi, aspect, direction, Vec3::UnitY());
            const Eigen::Matrix4d m = camera.projection(aspect) * camera.view();
            for (int c = 0; c < 8; ++c) {
                const Vec3 p(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(), c & 4 ? hi.z() : lo.z());
                const Eigen::Vector4d q = m * p.homogeneous();
                ASSERT_GT(q.w(), 0);
                EXPECT_LT(std::abs(q.x() / q.w()), 1) << "aspect " << aspect << " corner " << c;
                EXPECT_LT(std::abs(q.y() / q.w()), 1) << "aspect " << aspect << " corner " << c;
                EXPECT_GT(q.z() / q.w(), -1);
                EXPECT_LT(q.z() / q.w(), 1);
            }
        }
}

TEST(Camera, TheTargetLandsInTheImageCentreAndUpPointsUp)
{
    Camera camera;
    camera.eye = Vec3(3, 2, 5);
    camera.target = Vec3(0.5, 0.1, -0.2);
    const Eigen::Matrix4d m = camera.projection(1.5) * camera.view();
    const Eigen::Vector4d centre = m * camera.target.homogeneous();
    EXPECT_NEAR(centre.x() / centre.w(), 0, 1e-12);
    EXPECT_NEAR(centre.y() / centre.w(), 0, 1e-12);
    const Eigen::Vector4d above = m * (camera.target + 0.1 * Vec3::UnitY()).homogeneous();
    EXPECT_GT(above.y() / above.w(), 0);
}

}  // namespace
}  // namespace sinew::render
