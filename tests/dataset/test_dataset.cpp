#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/error.hpp"
#include "core/io.hpp"
#include "dataset/dataset.hpp"
#include "dataset/groundtruth.hpp"
#include "dataset/png_io.hpp"
#include "dataset/scene_cloud.hpp"

namespace fs = std::filesystem;
using namespace modelseg;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("modelseg_test_dataset_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A 64 x 48 organized cloud: a plane at depth `z` with a NaN hole.
SceneCloud plane_cloud(float z, int w = 64, int h = 48) {
  SceneCloud c;
  c.width = static_cast<std::uint32_t>(w);
  c.height = static_cast<std::uint32_t>(h);
  c.is_dense = false;
  c.points.resize(static_cast<std::size_t>(w) * h);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      ScenePoint& p = c.points[static_cast<std::size_t>(v) * w + u];
      p.x = (u - w / 2) * z / 52.5f;
      p.y = (v - h / 2) * z / 52.5f;
      p.z = z;
      p.r = static_cast<std::uint8_t>(u);
      p.g = static_cast<std::uint8_t>(v);
      p.b = 7;
      p.a = 255;
      if (u < 5) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
    }
  return c;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

GroundTruth small_gt(const std::string& scene, const std::string& category, const fs::path& labels) {
  GroundTruth gt;
  gt.scene = scene;
  gt.category = category;
  gt.camera.width = 64;
  gt.camera.height = 48;
  gt.camera.fx = gt.camera.fy = 52.5;
  gt.camera.cx = 31.5;
  gt.camera.cy = 23.5;
  GroundTruthInstance i;
  i.id = 1;
  i.model = "shaft";
  i.pose.translation() = Eigen::Vector3d(0.1, -0.05, 0.9);
  i.pose.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  i.visible_fraction = 0.75;
  i.visible_pixels = 30;
  i.unoccluded_pixels = 40;
  i.labelled_points = 28;
  gt.instances.push_back(i);
  gt.labels_file = labels;
  return gt;
}

// Writes one complete scene (cloud, ground truth, labels) into a dataset root.
void write_small_scene(const fs::path& root, const std::string& scene, const std::string& category) {
  save_scene_cloud(root / "scenes" / category / (scene + ".pcd"), plane_cloud(0.9f));
  const fs::path labels = root / "groundtruth" / (scene + ".labels.png");
  GroundTruth gt = small_gt(scene, category, labels);
  LabelImage l(64 * 48, 0);
  l[20 * 64 + 30] = 1;
  write_labels(labels, l, gt.camera);
  write_groundtruth(root / "groundtruth" / (scene + ".json"), gt);
}

const std::vector<std::string> names{"faceplate", "shaft"};

}  // namespace

TEST(SceneCloud, RoundTripKeepsEveryByte) {
  const fs::path d = fresh_dir("roundtrip");
  const SceneCloud c = plane_cloud(0.8f);
  save_scene_cloud(d / "a.pcd", c);
  const SceneCloudPtr back = load_scene_cloud(d / "a.pcd");
  ASSERT_EQ(back->width, 64u);
  ASSERT_EQ(back->height, 48u);
  for (std::size_t i = 0; i < c.size(); ++i) {
    EXPECT_EQ(std::isnan(c.points[i].z), std::isnan(back->points[i].z));
    if (!std::isnan(c.points[i].z)) {
      EXPECT_EQ(c.points[i].x, back->points[i].x);
    }
    EXPECT_EQ(c.points[i].rgba, back->points[i].rgba);
  }
  // Same cloud, same bytes.
  save_scene_cloud(d / "b.pcd", c);
  EXPECT_EQ(sha256_file(d / "a.pcd"), sha256_file(d / "b.pcd"));
  EXPECT_NE(read_text_file(d / "a.pcd").find("DATA binary_compressed"), std::string::npos);
}

TEST(SceneCloud, BadFilesNameTheFileAndTheProblem) {
  const fs::path d = fresh_dir("bad");
  EXPECT_NE(error_of([&] { load_scene_cloud(d / "missing.pcd"); }).find("missing.pcd: file not found"),
            std::string::npos);
  write_text_atomic(d / "garbage.pcd", "this is not a point cloud\n");
  EXPECT_NE(error_of([&] { load_scene_cloud(d / "garbage.pcd"); }).find("garbage.pcd"), std::string::npos);

  save_scene_cloud(d / "full.pcd", plane_cloud(0.8f));
  const std::string bytes = read_text_file(d / "full.pcd");
  write_text_atomic(d / "truncated.pcd", bytes.substr(0, bytes.size() * 2 / 3));
  const std::string trunc = error_of([&] { load_scene_cloud(d / "truncated.pcd"); });
  EXPECT_NE(trunc.find("truncated.pcd"), std::string::npos) << trunc;

  SceneCloud flat = plane_cloud(0.8f);
  flat.width = static_cast<std::uint32_t>(flat.size());
  flat.height = 1;
  save_scene_cloud(d / "flat.pcd", flat);
  // Unorganized scenes are read as they are (the methods see them through a virtual camera).
  const SceneCloudPtr unorganized = load_scene_cloud(d / "flat.pcd");
  EXPECT_EQ(unorganized->height, 1u);
  EXPECT_EQ(unorganized->size(), flat.size());

  save_scene_cloud(d / "mm.pcd", plane_cloud(800.0f));
  const std::string mm = error_of([&] { load_scene_cloud(d / "mm.pcd"); });
  EXPECT_NE(mm.find("mm.pcd: implausible units"), std::string::npos) << mm;

  SceneCloud empty = plane_cloud(0.8f);
  for (auto& p : empty.points) p.z = std::numeric_limits<float>::quiet_NaN();
  save_scene_cloud(d / "nan.pcd", empty);
  EXPECT_NE(error_of([&] { load_scene_cloud(d / "nan.pcd"); }).find("has no finite point"),
            std::string::npos);
}

TEST(GroundTruth, RoundTripAndLabels) {
  const fs::path d = fresh_dir("gt");
  GroundTruth gt = small_gt("s1", "dense", d / "s1.labels.png");
  write_groundtruth(d / "s1.json", gt);
  const GroundTruth back = read_groundtruth(d / "s1.json");
  EXPECT_EQ(back.scene, "s1");
  EXPECT_EQ(back.category, "dense");
  EXPECT_EQ(back.camera.width, 64);
  EXPECT_DOUBLE_EQ(back.camera.fx, 52.5);
  ASSERT_EQ(back.instances.size(), 1u);
  EXPECT_EQ(back.instances[0].model, "shaft");
  EXPECT_TRUE(back.instances[0].pose.isApprox(gt.instances[0].pose, 1e-12));
  EXPECT_DOUBLE_EQ(back.instances[0].visible_fraction, 0.75);
  EXPECT_EQ(back.instances[0].unoccluded_pixels, 40);
  EXPECT_EQ(back.labels_file, d / "s1.labels.png");

  LabelImage l(64 * 48);
  for (std::size_t i = 0; i < l.size(); ++i) l[i] = static_cast<std::uint32_t>(i % 7 == 0 ? 300 + i % 5 : 0);
  write_labels(gt.labels_file, l, gt.camera);
  EXPECT_EQ(read_labels(gt.labels_file, gt.camera), l);
  CameraIntrinsics other = gt.camera;
  other.width = 640;
  EXPECT_NE(error_of([&] { read_labels(gt.labels_file, other); }).find("label image is 64 x 48"),
            std::string::npos);
}

TEST(GroundTruth, MissingCameraOrBadPoseIsAnError) {
  const fs::path d = fresh_dir("gtbad");
  nlohmann::json j = groundtruth_to_json(small_gt("s1", "dense", d / "s1.labels.png"));
  nlohmann::json no_cam = j;
  no_cam.erase("camera");
  write_json_atomic(d / "a.json", no_cam);
  EXPECT_NE(error_of([&] { read_groundtruth(d / "a.json"); }).find("a.json: ground truth has no \"camera\""),
            std::string::npos);
  nlohmann::json no_fx = j;
  no_fx["camera"].erase("fx");
  write_json_atomic(d / "b.json", no_fx);
  EXPECT_NE(error_of([&] { read_groundtruth(d / "b.json"); }).find("camera has no \"fx\""),
            std::string::npos);
  nlohmann::json bad_pose = j;
  bad_pose["instances"][0]["pose"][0] = 3.0;
  write_json_atomic(d / "c.json", bad_pose);
  EXPECT_NE(error_of([&] { read_groundtruth(d / "c.json"); }).find("instances[0].pose"), std::string::npos);
  // Issue 32: a pose whose bottom row is not 0 0 0 1 is refused naming the file and the object.
  nlohmann::json projective = j;
  projective["instances"][0]["pose"][14] = 0.5;
  write_json_atomic(d / "p.json", projective);
  const std::string p = error_of([&] { read_groundtruth(d / "p.json"); });
  EXPECT_NE(p.find((d / "p.json").string() + ": instances[0].pose (model \"" +
                   j["instances"][0]["model"].get<std::string>() +
                   "\"): pose's bottom row is 0 0 0.5 1, expected 0 0 0 1"),
            std::string::npos)
      << p;
  write_text_atomic(d / "d.json", "{ not json");
  EXPECT_NE(error_of([&] { read_groundtruth(d / "d.json"); }).find("d.json: invalid JSON"),
            std::string::npos);
}

TEST(Dataset, ListsByCategoryAndChecksDeeply) {
  const fs::path root = fresh_dir("ok");
  write_small_scene(root, "simple_02", "simple");
  write_small_scene(root, "simple_01", "simple");
  write_small_scene(root, "assembled_01", "assembled");
  write_small_scene(root, "capture_a", "mine");
  const Dataset ds = load_dataset(root, names);
  ASSERT_EQ(ds.scenes.size(), 4u);
  EXPECT_EQ(ds.categories(), (std::vector<std::string>{"simple", "assembled", "mine"}));
  EXPECT_EQ(ds.scenes[0].name, "simple_01");
  EXPECT_EQ(ds.in_category("simple").size(), 2u);
  EXPECT_EQ(ds.at("capture_a").category, "mine");
  EXPECT_TRUE(check_dataset(root, names, {true}).empty());
}

TEST(Dataset, MismatchesAreListedWithTheirFiles) {
  const fs::path root = fresh_dir("mismatch");
  write_small_scene(root, "simple_01", "simple");
  write_small_scene(root, "dense_01", "dense");
  write_small_scene(root, "clutter_01", "clutter");
  fs::remove(root / "groundtruth" / "dense_01.json");          // scene without ground truth
  fs::remove(root / "scenes" / "clutter" / "clutter_01.pcd");  // ground truth without scene
  const auto problems = check_dataset(root, {"faceplate"});    // "shaft" unknown
  std::string all;
  for (const auto& p : problems) all += p + "\n";
  EXPECT_NE(all.find("dense_01.pcd: scene without ground truth"), std::string::npos) << all;
  EXPECT_NE(all.find("clutter_01.json: ground truth without a scene"), std::string::npos) << all;
  EXPECT_NE(all.find("simple_01.json: instance 1 names unknown model \"shaft\""), std::string::npos) << all;
  EXPECT_THROW(load_dataset(root, names), InputError);
}

TEST(Dataset, DeepCheckFindsLabelsOnInvalidPoints) {
  const fs::path root = fresh_dir("deep");
  write_small_scene(root, "simple_01", "simple");
  const GroundTruth gt = read_groundtruth(root / "groundtruth" / "simple_01.json");
  LabelImage l(64 * 48, 0);
  l[20 * 64 + 2] = 1;  // u = 2 is NaN in plane_cloud
  write_labels(gt.labels_file, l, gt.camera);
  EXPECT_TRUE(check_dataset(root, names).empty());
  const auto problems = check_dataset(root, names, {true});
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("1 labelled pixels have no finite point"), std::string::npos);
}

TEST(Png, RgbAndGrayRoundTrip) {
  const fs::path d = fresh_dir("png");
  std::vector<std::uint8_t> rgb(5 * 3 * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<std::uint8_t>(i * 5);
  write_png_rgb8(d / "c.png", 5, 3, rgb);
  const Rgb8Image back = read_png_rgb8(d / "c.png");
  EXPECT_EQ(back.width, 5);
  EXPECT_EQ(back.rgb, rgb);
  write_text_atomic(d / "bad.png", "\x89PNG\r\n\x1a\n garbage");
  EXPECT_NE(error_of([&] { read_png_gray16(d / "bad.png"); }).find("bad.png: corrupt or truncated PNG"),
            std::string::npos);
  EXPECT_NE(error_of([&] { read_png_gray16(d / "c.png"); }).find("expected a single-channel"),
            std::string::npos);
}
