// Tests for sim/renderer.h.
#include "sim/renderer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <barrier>
#include <thread>
#include <vector>

#include "sim/camera_rig.h"
#include "sim/world.h"

namespace ttlab::sim {
namespace {

std::vector<std::string>* g_warnings = nullptr;

void recordWarning(const char* message) {
  if (g_warnings) g_warnings->push_back(message);
}

// Compiles an MJCF string through MuJoCo's virtual file system.
mjModel* loadXmlString(const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  EXPECT_EQ(mj_makeEmptyFileVFS(vfs.get(), "model.xml", static_cast<int>(xml.size())), 0);
  const int index = mj_findFileVFS(vfs.get(), "model.xml");
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* model = mj_loadXML("model.xml", vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  EXPECT_NE(model, nullptr) << error;
  EXPECT_STREQ(error, "");
  return model;
}

// The default ceiling rig over a dark floor with an orange 40 mm ball; the ball's free joint lets
// tests place it anywhere.
std::string ballSceneXml(const std::vector<CameraModel>& cameras) {
  std::string xml = rigToMjcf(cameras);
  const std::string cameras_body =
      xml.substr(xml.find("<worldbody>") + 11, xml.find("</worldbody>") - xml.find("<worldbody>") - 11);
  return R"(
<mujoco model="ball scene">
  <visual><headlight ambient="0.3 0.3 0.3" diffuse="0.4 0.4 0.4" specular="0 0 0"/></visual>
  <worldbody>
    <light name="ceiling" pos="0 0 3" dir="0 0 -1" directional="true" castshadow="false"/>
    <geom name="floor" type="plane" size="6 6 0.1" rgba="0.15 0.15 0.2 1"/>
    <body name="ball" pos="0 0 1.2">
      <freejoint/>
      <geom name="ball" type="sphere" size="0.02" mass="0.0027" rgba="1 0.5 0.05 1"/>
    </body>
)" + cameras_body + R"(
  </worldbody>
</mujoco>)";
}

class RendererTest : public ::testing::Test {
 protected:
  void SetUp() override {
    g_warnings = &warnings_;
    mju_user_warning = recordWarning;
    cameras_ = makeCeilingRig(CeilingRigOptions{});
    model_ = loadXmlString(ballSceneXml(cameras_));
    ASSERT_NE(model_, nullptr);
    data_ = mj_makeData(model_);
  }
  void TearDown() override {
    mj_deleteData(data_);
    mj_deleteModel(model_);
    mju_user_warning = nullptr;
    g_warnings = nullptr;
    EXPECT_THAT(warnings_, ::testing::IsEmpty());
  }

  void placeBall(const Eigen::Vector3d& p_W) {
    for (int i = 0; i < 3; ++i) data_->qpos[i] = p_W[i];
    mj_forward(model_, data_);
    for (int i = 0; i < mjNWARNING; ++i) EXPECT_EQ(data_->warning[i].number, 0) << "warning " << i;
  }

  std::vector<std::string> warnings_;
  std::vector<CameraModel> cameras_;
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
};

struct Blob {
  int pixels = 0;
  Eigen::Vector2d centroid_px = Eigen::Vector2d::Zero();  // (u, v) = (column, row)
  int min_row = 1 << 30;
  int max_row = -1;
};

// The ball's pixels: those that differ from the same view without the ball.
Blob ballBlob(const RgbImage& with_ball, const RgbImage& background) {
  Blob blob;
  for (int row = 0; row < with_ball.height_px; ++row) {
    for (int col = 0; col < with_ball.width_px; ++col) {
      const std::uint8_t* a = with_ball.pixel(row, col);
      const std::uint8_t* b = background.pixel(row, col);
      const int difference = std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
      if (difference > 30) {
        ++blob.pixels;
        blob.centroid_px += Eigen::Vector2d(col, row);
        blob.min_row = std::min(blob.min_row, row);
        blob.max_row = std::max(blob.max_row, row);
      }
    }
  }
  if (blob.pixels > 0) blob.centroid_px /= blob.pixels;
  return blob;
}

const Eigen::Vector3d kBallOutOfView{0.0, 0.0, -5.0};  // below the floor

TEST_F(RendererTest, BallCentroidMatchesPinholeProjection) {
  // Ball positions over the table and in the flight volume above it; each camera sees all of them.
  // Tolerance 0.35 px: a ~5 px wide disc rasterized without anti-aliasing has a centroid
  // quantization error of up to ~0.3 px, and the earlier measurement here was 0.35 px at most.
  // The sphere's perspective bias (centre of the image ellipse vs image of the centre) is
  // f (r/d)^2 tan(theta) < 0.02 px at d > 2.5 m. Checked with the fast default tessellation and
  // with MuJoCo's own (28 x 16).
  RenderOptions mujoco_detail;
  mujoco_detail.curve_slices = 0;
  mujoco_detail.curve_stacks = 0;
  for (const RenderOptions& options : {RenderOptions{}, mujoco_detail}) {
    Renderer renderer(model_, options);
    std::vector<CameraImage> background;
    placeBall(kBallOutOfView);
    renderer.render(data_, background);
    std::vector<CameraImage> frames;
    double max_error_px = 0.0;
    double sum_error_px = 0.0;
    int count = 0;
    for (double y : {-1.2, -0.6, 0.0, 0.6, 1.2}) {
      for (double x : {-0.6, 0.0, 0.6}) {
        for (double z : {0.9, 1.3}) {
          const Eigen::Vector3d p_WBall(x, y, z);
          placeBall(p_WBall);
          renderer.render(data_, frames);
          for (int c = 0; c < renderer.numCameras(); ++c) {
            const CameraModel camera =
                cameraFromModel(*model_, *data_, frames[c].camera_id, 640, 480);
            const Blob blob = ballBlob(frames[c].image, background[c].image);
            ASSERT_GT(blob.pixels, 10) << "camera " << c << " at " << p_WBall.transpose();
            const double error_px = (blob.centroid_px - projectPoint(camera, p_WBall)).norm();
            max_error_px = std::max(max_error_px, error_px);
            sum_error_px += error_px;
            ++count;
          }
        }
      }
    }
    const std::string detail = options.curve_slices > 0 ? "fast" : "mujoco";
    RecordProperty("max_centroid_error_px_" + detail, std::to_string(max_error_px));
    RecordProperty("mean_centroid_error_px_" + detail, std::to_string(sum_error_px / count));
    EXPECT_LT(max_error_px, 0.35) << detail;
    // A systematic offset (a half-pixel convention error is 0.71 px) would move the mean as well.
    EXPECT_LT(sum_error_px / count, 0.2) << detail;
  }
}

TEST_F(RendererTest, CoarsePlaneGridLooksNearlyTheSame) {
  // The floor's lighting grid is a speed option: with directional lights (the scene's and the
  // headlight) only the specular term varies over a flat plane (MuJoCo lights with a local
  // viewer), and it is interpolated between grid vertices. Measured: 11% of the pixels change by
  // 2-9 of 255 levels, two pixels on geometry edges by ~65. Bounds: 99.9% of pixels within 10
  // levels, mean absolute difference below 1 level; a broken floor or a moved camera fails both.
  RenderOptions model_grid;
  model_grid.plane_grid_m = 0.0;
  Renderer coarse(model_, RenderOptions{}, {"cam0"});
  Renderer fine(model_, model_grid, {"cam0"});
  placeBall(Eigen::Vector3d(0.0, 0.0, 1.0));
  std::vector<CameraImage> coarse_frames;
  std::vector<CameraImage> fine_frames;
  coarse.render(data_, coarse_frames);
  fine.render(data_, fine_frames);
  const RgbImage& a = coarse_frames[0].image;
  const RgbImage& b = fine_frames[0].image;
  int far_pixels = 0;
  double sum_difference = 0.0;
  for (int row = 0; row < a.height_px; ++row) {
    for (int col = 0; col < a.width_px; ++col) {
      int difference = 0;
      for (int k = 0; k < 3; ++k) {
        const int d = std::abs(a.pixel(row, col)[k] - b.pixel(row, col)[k]);
        difference = std::max(difference, d);
        sum_difference += d;
      }
      if (difference > 10) ++far_pixels;
    }
  }
  const double pixels = static_cast<double>(a.width_px) * a.height_px;
  EXPECT_LT(far_pixels, 0.001 * pixels);
  EXPECT_LT(sum_difference / (3.0 * pixels), 1.0);
}

TEST(RendererWorldTest, BallCentroidMatchesProjectionInTheLab) {
  // The same check on the full lab of models/scene.xml and its cameras.xml: arms, rackets, table
  // and net around the ball. Positions over the middle of the table, where no arm can hide it.
  // Tolerance as in BallCentroidMatchesPinholeProjection.
  std::vector<std::string> warnings;
  g_warnings = &warnings;
  mju_user_warning = recordWarning;
  World world;
  world.resetHome();
  world.setBall(BallState{Eigen::Vector3d(0.0, 0.0, -5.0), Eigen::Vector3d::Zero(),
                          Eigen::Vector3d::Zero()});
  world.forward();
  Renderer renderer(world.model(), RenderOptions{});
  ASSERT_EQ(renderer.numCameras(), 4);
  std::vector<CameraImage> background;
  renderer.render(world.data(), background);
  std::vector<CameraImage> frames;
  double max_error_px = 0.0;
  for (double y : {-0.5, 0.0, 0.5}) {
    for (double x : {-0.4, 0.4}) {
      const Eigen::Vector3d p_WBall(x, y, 1.1);
      world.setBall(BallState{p_WBall, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
      world.forward();
      renderer.render(world.data(), frames);
      for (int c = 0; c < renderer.numCameras(); ++c) {
        const CameraModel camera =
            cameraFromModel(*world.model(), *world.data(), frames[c].camera_id, 640, 480);
        const Blob blob = ballBlob(frames[c].image, background[c].image);
        ASSERT_GT(blob.pixels, 10) << frames[c].camera_name << " at " << p_WBall.transpose();
        max_error_px = std::max(max_error_px,
                                (blob.centroid_px - projectPoint(camera, p_WBall)).norm());
      }
    }
  }
  RecordProperty("max_centroid_error_px_lab", std::to_string(max_error_px));
  EXPECT_LT(max_error_px, 0.35);
  EXPECT_EQ(world.warningCount(), 0);
  mju_user_warning = nullptr;
  g_warnings = nullptr;
  EXPECT_THAT(warnings, ::testing::IsEmpty());
}

// Pixels of `region` (an image of renderRegions) against the same pixels of `full`.
struct RegionDifference {
  int pixels = 0;
  int differing_pixels = 0;  // any channel differs
  int max_channel_difference = 0;
};

// `shift_px` moves the compared full-image pixels right (a negative control).
RegionDifference compareRegion(const CameraImage& region, const CameraImage& full,
                               int shift_px = 0) {
  RegionDifference d;
  for (int row = 0; row < region.image.height_px; ++row) {
    for (int col = 0; col < region.image.width_px; ++col) {
      const int full_col = std::clamp(region.region.left_px + col + shift_px, 0, full.image.width_px - 1);
      const std::uint8_t* a = region.image.pixel(row, col);
      const std::uint8_t* b = full.image.pixel(region.region.top_px + row, full_col);
      int worst = 0;
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(a[k] - b[k]));
      ++d.pixels;
      d.differing_pixels += worst > 0;
      d.max_channel_difference = std::max(d.max_channel_difference, worst);
    }
  }
  return d;
}

// The part `rect` of a full image, as its own image.
RgbImage crop(const RgbImage& full, const PixelRect& rect) {
  RgbImage out;
  out.width_px = rect.width_px;
  out.height_px = rect.height_px;
  for (int row = 0; row < rect.height_px; ++row) {
    const std::uint8_t* source = full.pixel(rect.top_px + row, rect.left_px);
    out.rgb.insert(out.rgb.end(), source, source + 3 * rect.width_px);
  }
  return out;
}

TEST(RendererWorldTest, RegionPixelsEqualTheFullImage) {
  // Regions of the full lab (arms, rackets, table, net, gun, ball) against the full image of the
  // same state: around the ball's projection in every camera, clipped at the image's edges, and
  // over parts of the scene away from the ball (where its geom is culled).
  // Tolerance: at most 0.1% of a region's pixels may differ. The off-axis frustum maps each pixel
  // centre to the same ray as the full one up to float rounding of the frustum, so vertices may
  // snap to a neighbouring point of llvmpipe's sub-pixel grid and a pixel whose centre lies that
  // close to a triangle edge flips to the other side's colour (by any amount; as between tiles,
  // TiledRenderingEqualsOneCameraAtATime). Measured: at most 6 pixels in a region. The negative
  // control: the same comparison against the full image shifted by one pixel must exceed the
  // tolerance around the ball, so a frustum off by a pixel, a flipped row order or a wrongly
  // culled geom would fail.
  // Detection: the ball's blob centroid (pixels differing from the ball-free view) in the region,
  // shifted by the region's corner, within 0.01 px of the full image's.
  World world;
  world.resetHome();
  world.setBall(BallState{Eigen::Vector3d(0.0, 0.0, -5.0), Eigen::Vector3d::Zero(),
                          Eigen::Vector3d::Zero()});
  world.forward();
  Renderer renderer(world.model(), RenderOptions{});
  std::vector<CameraImage> background, full, regions;
  renderer.render(world.data(), background);
  int culled_views = 0;
  RegionDifference worst;
  double max_centroid_px = 0.0;
  for (const Eigen::Vector3d& p_WBall :
       {Eigen::Vector3d(0.3, -0.4, 1.1), Eigen::Vector3d(-0.5, 1.2, 1.3),
        Eigen::Vector3d(0.1, 0.9, 0.95)}) {
    world.setBall(BallState{p_WBall, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
    world.forward();
    renderer.render(world.data(), full);
    std::vector<PixelRect> around_ball, elsewhere;
    for (int c = 0; c < renderer.numCameras(); ++c) {
      const CameraModel camera =
          cameraFromModel(*world.model(), *world.data(), full[c].camera_id, 640, 480);
      const Eigen::Vector2d uv = projectPoint(camera, p_WBall);
      around_ball.push_back(PixelRect{static_cast<int>(uv.x()) - 30, static_cast<int>(uv.y()) - 21,
                                      61, 43});
      elsewhere.push_back(c % 2 == 0 ? PixelRect{-40, 300, 250, 400} : PixelRect{200, 100, 320, 200});
    }
    for (const std::vector<PixelRect>& rects : {around_ball, elsewhere}) {
      renderer.renderRegions(world.data(), rects, regions);
      ASSERT_EQ(regions.size(), full.size());
      for (int c = 0; c < renderer.numCameras(); ++c) {
        ASSERT_FALSE(regions[c].region.empty());
        ASSERT_EQ(regions[c].image.width_px, regions[c].region.width_px);
        const RegionDifference d = compareRegion(regions[c], full[c]);
        EXPECT_LE(d.differing_pixels, d.pixels / 1000) << full[c].camera_name;
        worst.differing_pixels = std::max(worst.differing_pixels, d.differing_pixels);
        worst.max_channel_difference = std::max(worst.max_channel_difference, d.max_channel_difference);
        culled_views += renderer.drawnGeoms()[c] < renderer.sceneGeoms();
        if (&rects == &around_ball) {
          const Blob in_full = ballBlob(full[c].image, background[c].image);
          const Blob in_region = ballBlob(regions[c].image, crop(background[c].image, regions[c].region));
          ASSERT_GT(in_full.pixels, 10);
          EXPECT_GT(compareRegion(regions[c], full[c], 1).differing_pixels, d.pixels / 1000);
          ASSERT_EQ(in_region.pixels, in_full.pixels) << full[c].camera_name;
          const Eigen::Vector2d corner(regions[c].region.left_px, regions[c].region.top_px);
          max_centroid_px = std::max(max_centroid_px,
                                     (in_region.centroid_px + corner - in_full.centroid_px).norm());
        }
      }
    }
  }
  RecordProperty("region_max_differing_pixels", std::to_string(worst.differing_pixels));
  RecordProperty("region_max_channel_difference", std::to_string(worst.max_channel_difference));
  RecordProperty("region_max_centroid_difference_px", std::to_string(max_centroid_px));
  std::printf("region: max differing pixels %d, max channel difference %d, centroid %.4f px\n",
              worst.differing_pixels, worst.max_channel_difference, max_centroid_px);
  EXPECT_LT(max_centroid_px, 0.01);
  // Culling must have happened somewhere, or the test would not check it.
  EXPECT_GT(culled_views, 0);
}

TEST(RendererWorldTest, ReboundRendererDrawsTheNextWorldLikeANewOne) {
  // A renderer made for one episode's world, used (full and region frames), then rebound to the
  // next episode's world (the same scene loaded again, the ball elsewhere), must give exactly the
  // pixels of a renderer made for that world: nothing of the first world or of its last frame's
  // viewport and frustum may leak into the next. Tolerance: none, both draw the same scene with
  // the same state through the same llvmpipe code.
  const BallState first{Eigen::Vector3d(0.3, -0.4, 1.1), Eigen::Vector3d::Zero(),
                        Eigen::Vector3d::Zero()};
  const BallState next{Eigen::Vector3d(-0.2, 0.8, 1.0), Eigen::Vector3d::Zero(),
                       Eigen::Vector3d::Zero()};
  std::vector<CameraImage> frames, reused_full, reused_regions, fresh_full, fresh_regions;
  const std::vector<PixelRect> rects(4, PixelRect{250, 180, 64, 48});
  auto reused = std::make_unique<World>();
  reused->resetHome();
  reused->setBall(first);
  reused->forward();
  Renderer renderer(reused->model(), RenderOptions{});
  renderer.render(reused->data(), frames);
  const std::vector<std::uint8_t> first_full = frames[0].image.rgb;
  renderer.renderRegions(reused->data(), std::vector<PixelRect>(4, PixelRect{10, 20, 30, 40}), frames);
  reused.reset();

  World world;
  world.resetHome();
  world.setBall(next);
  world.forward();
  ASSERT_TRUE(renderer.rebind(world.model()));
  renderer.renderRegions(world.data(), rects, reused_regions);
  renderer.render(world.data(), reused_full);
  Renderer fresh(world.model(), RenderOptions{});
  fresh.renderRegions(world.data(), rects, fresh_regions);
  fresh.render(world.data(), fresh_full);
  ASSERT_EQ(reused_full.size(), 4u);
  for (int c = 0; c < 4; ++c) {
    EXPECT_EQ(reused_full[c].image.rgb, fresh_full[c].image.rgb) << reused_full[c].camera_name;
    EXPECT_EQ(reused_regions[c].image.rgb, fresh_regions[c].image.rgb)
        << reused_regions[c].camera_name;
  }
  // The ball moved between the worlds, so equal images are not stale ones.
  EXPECT_NE(first_full, fresh_full[0].image.rgb);
}

TEST(RendererWorldTest, RebindRefusesADifferentScene) {
  // The same number of cameras, 10 cm lower: as many geoms and meshes, other content. A rebind
  // that compared sizes or camera names only would accept it.
  World lab;
  CeilingRigOptions lower;
  lower.ceiling_height_m -= 0.1;
  WorldConfig other_config;
  other_config.cameras_mjcf = rigToMjcf(makeCeilingRig(lower));
  World other(other_config);
  ASSERT_EQ(other.model()->ncam, lab.model()->ncam);
  ASSERT_EQ(other.model()->nbuffer, lab.model()->nbuffer);
  Renderer renderer(lab.model(), RenderOptions{});
  EXPECT_FALSE(renderer.rebind(other.model()));
  World same;
  EXPECT_TRUE(renderer.rebind(same.model()));
}

TEST_F(RendererTest, RendererHandedToAnotherThreadKeepsDrawing) {
  // The pattern of a renderer pool, 30 times over: thread A draws with `handed`, hands it to
  // thread B, and draws with a renderer of its own while B draws with `handed`. A context left
  // current in A would be unbound by A's next make-current while B draws with it (it crashed
  // runs that way; this test crashed in about one run of five with 1 hand-over, so it has 30).
  // Every image must also stay that of a renderer used by one thread alone.
  placeBall(Eigen::Vector3d(0.2, 0.3, 1.0));
  Renderer handed(model_, RenderOptions{});
  std::vector<CameraImage> expected;
  handed.render(data_, expected);
  mjData* data_b = mj_makeData(model_);
  mj_copyData(data_b, model_, data_);
  constexpr int kHandOvers = 30;
  int mismatches_a = 0, mismatches_b = 0;
  std::barrier step(2);
  std::thread a([&] {
    Renderer own(model_, RenderOptions{});
    std::vector<CameraImage> frames;
    for (int i = 0; i < kHandOvers; ++i) {
      handed.render(data_, frames);
      mismatches_a += frames[0].image.rgb != expected[0].image.rgb;
      step.arrive_and_wait();  // handed over
      own.render(data_, frames);
      mismatches_a += frames[0].image.rgb != expected[0].image.rgb;
      step.arrive_and_wait();  // handed back
    }
  });
  std::thread b([&] {
    std::vector<CameraImage> frames;
    for (int i = 0; i < kHandOvers; ++i) {
      step.arrive_and_wait();
      handed.render(data_b, frames);
      mismatches_b += frames[0].image.rgb != expected[0].image.rgb;
      step.arrive_and_wait();
    }
  });
  a.join();
  b.join();
  mj_deleteData(data_b);
  EXPECT_EQ(mismatches_a, 0);
  EXPECT_EQ(mismatches_b, 0);
}

TEST_F(RendererTest, RegionsAreClippedAndEmptyRegionsSkipTheCamera) {
  Renderer renderer(model_, RenderOptions{});
  placeBall(Eigen::Vector3d(0.0, 0.0, 1.0));
  std::vector<CameraImage> frames;
  const std::vector<PixelRect> rects = {PixelRect{600, 450, 100, 100}, PixelRect{},
                                        PixelRect{700, 0, 10, 10}, PixelRect{0, 0, 640, 480}};
  renderer.renderRegions(data_, rects, frames);
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_EQ(frames[0].region.width_px, 40);
  EXPECT_EQ(frames[0].region.height_px, 30);
  EXPECT_EQ(frames[0].image.rgb.size(), 3u * 40 * 30);
  EXPECT_TRUE(frames[1].region.empty());
  EXPECT_TRUE(frames[1].image.rgb.empty());
  EXPECT_TRUE(frames[2].region.empty());  // wholly right of the image
  EXPECT_EQ(frames[3].image.width_px, 640);
  std::vector<CameraImage> full;
  renderer.render(data_, full);
  EXPECT_EQ(compareRegion(frames[3], full[3]).differing_pixels, 0);
  EXPECT_THROW(renderer.renderRegions(data_, {PixelRect{}}, frames), std::invalid_argument);
}

TEST_F(RendererTest, RowsComeOutTopDown) {
  Renderer renderer(model_, RenderOptions{}, {"cam0"});
  std::vector<CameraImage> background;
  placeBall(kBallOutOfView);
  renderer.render(data_, background);
  // A point 0.5 m above the table centre lies along the camera's up direction from the optical
  // axis, so it must be drawn in the top half of the image.
  const CameraModel camera = cameraFromModel(*model_, *data_, renderer.cameraIds()[0], 640, 480);
  const Eigen::Vector3d p_WBall(0.0, 0.0, 1.26);
  ASSERT_LT(projectPoint(camera, p_WBall).y(), 200.0);
  std::vector<CameraImage> frames;
  placeBall(p_WBall);
  renderer.render(data_, frames);
  const Blob blob = ballBlob(frames[0].image, background[0].image);
  ASSERT_GT(blob.pixels, 10);
  EXPECT_LT(blob.max_row, 240);
}

TEST_F(RendererTest, TiledRenderingEqualsOneCameraAtATime) {
  RenderOptions tiled_options;
  tiled_options.tile_cameras = true;
  Renderer tiled(model_, tiled_options);
  Renderer separate(model_, RenderOptions{});
  placeBall(Eigen::Vector3d(0.3, -0.2, 1.0));
  std::vector<CameraImage> tiled_frames;
  std::vector<CameraImage> separate_frames;
  tiled.render(data_, tiled_frames);
  separate.render(data_, separate_frames);
  ASSERT_EQ(tiled_frames.size(), 4u);
  ASSERT_EQ(separate_frames.size(), 4u);
  for (int c = 0; c < 4; ++c) {
    // The viewport transform of a tile differs from that of a lone image by an integer offset,
    // computed in float: a handful of edge pixels whose coverage test sits exactly on the edge may
    // flip. Allow 0.01% of the bytes (92 of 921600); a tile layout error changes most of them.
    int differing_bytes = 0;
    for (std::size_t k = 0; k < tiled_frames[c].image.rgb.size(); ++k) {
      if (tiled_frames[c].image.rgb[k] != separate_frames[c].image.rgb[k]) ++differing_bytes;
    }
    EXPECT_LE(differing_bytes, 92) << "camera " << c;
  }
}

TEST_F(RendererTest, FramesCarryTheSimulationTimeAndCameraNames) {
  Renderer renderer(model_, RenderOptions{});
  placeBall(Eigen::Vector3d(0.0, 0.0, 1.0));
  for (int i = 0; i < 7; ++i) mj_step(model_, data_);
  std::vector<CameraImage> frames;
  renderer.render(data_, frames);
  ASSERT_EQ(frames.size(), 4u);
  for (int c = 0; c < 4; ++c) {
    EXPECT_DOUBLE_EQ(frames[c].time_s, data_->time);
    EXPECT_EQ(frames[c].camera_name, "cam" + std::to_string(c));
    EXPECT_EQ(frames[c].camera_id, c);
    EXPECT_EQ(frames[c].image.rgb.size(), 640u * 480u * 3u);
  }
  EXPECT_GT(data_->time, 0.0);
}

TEST_F(RendererTest, RejectsUnknownCameraName) {
  try {
    Renderer renderer(model_, RenderOptions{}, {"no_such_camera"});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "Renderer: model has no camera named 'no_such_camera'");
  }
}

TEST_F(RendererTest, ShadowsAndMultisamplingChangeTheImage) {
  // The speed options must reach the renderer: with shadows the ball's shadow darkens the floor,
  // and multisampling blends the ball's edge pixels.
  RenderOptions plain;
  plain.width_px = 320;
  plain.height_px = 240;
  RenderOptions fancy = plain;
  fancy.shadows = true;
  fancy.msaa_samples = 4;
  Renderer plain_renderer(model_, plain, {"cam0"});
  Renderer fancy_renderer(model_, fancy, {"cam0"});
  placeBall(Eigen::Vector3d(0.0, 0.0, 0.9));
  std::vector<CameraImage> plain_frames;
  std::vector<CameraImage> fancy_frames;
  plain_renderer.render(data_, plain_frames);
  fancy_renderer.render(data_, fancy_frames);
  EXPECT_NE(plain_frames[0].image.rgb, fancy_frames[0].image.rgb);
}

}  // namespace
}  // namespace ttlab::sim
