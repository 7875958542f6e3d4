// BOP import and export of datasets (issue 14): the bundled dataset exported to BOP and imported
// back gives the same clouds (within the depth quantisation), ground truth and labels; bad BOP
// folders are clear errors naming the file, exit 2 from the CLI.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/source_dir.hpp"
#include "dataset/bop_export.hpp"
#include "dataset/bop_ids.hpp"
#include "dataset/bop_import.hpp"
#include "dataset/bop_import_json.hpp"
#include "dataset/dataset.hpp"
#include "dataset/png_io.hpp"
#include "dataset/scene_cloud.hpp"
#include "models/catalog.hpp"

namespace modelseg {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

const std::vector<std::string> kScenes{"simple_01", "dense_01", "clutter_01", "assembled_01"};

fs::path temp(const std::string& tag) {
  const fs::path d = fs::temp_directory_path() / ("modelseg_bop_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

/// `scenes` of the bundled dataset exported to a fresh folder.
fs::path export_scenes(const std::string& tag, const std::vector<std::string>& scenes) {
  const fs::path d = temp(tag);
  const Catalog catalog = load_catalog(default_catalog_path());
  BopExportOptions o;
  o.scenes = scenes;
  EXPECT_EQ(export_bop_dataset(load_dataset(source_dir(), catalog), catalog, d, o), int(scenes.size()));
  return d;
}

/// One scene per category exported to BOP, checked, imported back and compared.
TEST(BopRoundTrip, ExportWritesTheBopLayoutAndImportGivesTheSameCloudsGroundTruthAndLabels) {
  const fs::path d = export_scenes("export", kScenes);
  for (const char* f : {"camera.json", "models/models_info.json", "models/obj_000001.ply",
                        "models/obj_000007.ply", "test/000001/scene_camera.json", "test/000001/scene_gt.json",
                        "test/000001/scene_gt_info.json", "test/000001/depth/000001.png",
                        "test/000001/rgb/000001.png", "test/000001/mask_visib/000001_000000.png",
                        "test/000004/scene_gt.json", "test_targets_bop19.json", "bop.json"})
    EXPECT_TRUE(fs::exists(d / f)) << f;
  EXPECT_FALSE(fs::exists(d / "test" / "000005"));
  // bop_toolkit's evaluation reads the models from models_eval/: the same files as models/.
  for (const auto& f : fs::directory_iterator(d / "models")) {
    const fs::path eval = d / "models_eval" / f.path().filename();
    ASSERT_TRUE(fs::exists(eval)) << eval;
    EXPECT_EQ(read_text_file(eval), read_text_file(f.path())) << eval;
  }
  const json info = read_json(d / "models" / "models_info.json");
  // The shaft (obj 4) has the 7 discrete symmetries of its square collar, the round peg (obj 6)
  // a continuous one about z; diameters are in mm.
  EXPECT_NEAR(info["4"]["diameter"].get<double>(), 65.80, 0.01);
  ASSERT_TRUE(info["4"].contains("symmetries_discrete"));
  EXPECT_EQ(info["4"]["symmetries_discrete"].size(), 7u);
  ASSERT_TRUE(info["6"].contains("symmetries_continuous"));
  EXPECT_EQ(info["6"]["symmetries_continuous"][0]["axis"], json({0.0, 0.0, 1.0}));
  const json gt = read_json(d / "test" / "000001" / "scene_gt.json");
  const GroundTruth truth = read_groundtruth(fs::path(source_dir()) / "groundtruth" / "simple_01.json");
  ASSERT_EQ(gt["1"].size(), truth.instances.size());
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(gt["1"][0]["cam_t_m2c"][k].get<double>(), 1000.0 * truth.instances[0].pose.translation()[k],
                1e-6);
  const json cam = read_json(d / "test" / "000001" / "scene_camera.json");
  EXPECT_EQ(cam["1"]["cam_K"][0].get<double>(), truth.camera.fx);
  EXPECT_EQ(cam["1"]["depth_scale"].get<double>(), 0.1);

  const fs::path back = temp("back");
  BopImportOptions o;
  o.bop = d;
  const BopImportSummary s = import_bop_dataset(o, back);
  EXPECT_EQ(s.images, 4);
  EXPECT_EQ(s.scenes, 4);
  EXPECT_EQ(s.models, 7);
  const Catalog catalog = load_catalog(back / "models" / "models.json");
  const Catalog original = load_catalog(default_catalog_path());
  ASSERT_EQ(catalog.models.size(), original.models.size());
  for (std::size_t m = 0; m < catalog.models.size(); ++m) {
    EXPECT_EQ(catalog.models[m].name, original.models[m].name);
    EXPECT_NEAR(catalog.models[m].diameter, original.models[m].diameter, 1e-9);
    EXPECT_EQ(catalog.models[m].symmetries_continuous.size(),
              original.models[m].symmetries_continuous.size());
    EXPECT_EQ(catalog.models[m].symmetries_discrete.size(), original.models[m].symmetries_discrete.size());
  }
  const Dataset ds = load_dataset(back, catalog);
  ASSERT_EQ(ds.scenes.size(), 4u);
  for (const auto& name : kScenes) {
    const DatasetScene& a = ds.at(name);
    const GroundTruth ga = read_groundtruth(a.groundtruth_file);
    const GroundTruth gb = read_groundtruth(fs::path(source_dir()) / "groundtruth" / (name + ".json"));
    EXPECT_EQ(ga.category, gb.category);
    EXPECT_EQ(a.category, gb.category);
    EXPECT_EQ(ga.camera.fx, gb.camera.fx);
    EXPECT_EQ(ga.camera.cy, gb.camera.cy);
    EXPECT_TRUE(ga.camera_to_world.isApprox(gb.camera_to_world, 1e-9));
    ASSERT_EQ(ga.instances.size(), gb.instances.size());
    for (std::size_t k = 0; k < ga.instances.size(); ++k) {
      EXPECT_EQ(ga.instances[k].id, gb.instances[k].id);
      EXPECT_EQ(ga.instances[k].model, gb.instances[k].model);
      EXPECT_LT((ga.instances[k].pose.matrix() - gb.instances[k].pose.matrix()).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_DOUBLE_EQ(ga.instances[k].visible_fraction, gb.instances[k].visible_fraction);
    }
    EXPECT_EQ(read_labels(ga.labels_file, ga.camera), read_labels(gb.labels_file, gb.camera)) << name;
    const SceneCloudPtr ca = load_scene_cloud(a.cloud_file);
    const SceneCloudPtr cb =
        load_scene_cloud(fs::path(source_dir()) / "scenes" / gb.category / (name + ".pcd"));
    ASSERT_EQ(ca->size(), cb->size());
    double dz = 0, dxy = 0;
    std::size_t finite = 0, colour = 0;
    for (std::size_t i = 0; i < ca->size(); ++i) {
      const auto &p = ca->points[i], &q = cb->points[i];
      ASSERT_EQ(std::isfinite(p.z), std::isfinite(q.z)) << name << " pixel " << i;
      colour += p.r != q.r || p.g != q.g || p.b != q.b;
      if (!std::isfinite(p.z)) continue;
      ++finite;
      dz = std::max(dz, double(std::abs(p.z - q.z)));
      dxy = std::max(dxy, double(std::max(std::abs(p.x - q.x), std::abs(p.y - q.y))));
    }
    EXPECT_GT(finite, 100000u);
    EXPECT_EQ(colour, 0u) << name;
    EXPECT_LE(dz, 0.05e-3 + 1e-6) << name << ": depth quantisation is 0.1 mm";
    EXPECT_LE(dxy, 0.1e-3) << name << ": x, y follow from depth and the pixel ray";
  }
}

// ---- bad input -------------------------------------------------------------------------------

/// simple_01 alone as a BOP folder (scene 1, image 1) for a test to break.
fs::path copy_of_export(const std::string& tag) { return export_scenes(tag, {"simple_01"}); }

std::string import_error(const fs::path& bop, const fs::path& out) {
  BopImportOptions o;
  o.bop = bop;
  try {
    import_bop_dataset(o, out);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

int run_cli(const std::string& args, std::string& err) {
  const char* bin = std::getenv("MODELSEG_BINARY");
  const fs::path errfile =
      fs::temp_directory_path() / ("modelseg_bop_cli_" + std::to_string(::getpid()) + ".err");
  const int rc = std::system((std::string(bin) + " " + args + " > /dev/null 2> " + errfile.string()).c_str());
  err = read_text_file(errfile);
  fs::remove(errfile);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/// The library's error names the file; the CLI exits 2 with it; nothing is written.
void expect_bad(const fs::path& bop, const std::string& file, const std::string& problem) {
  const fs::path out = temp("out");
  const std::string e = import_error(bop, out);
  EXPECT_NE(e.find(file), std::string::npos) << e;
  EXPECT_NE(e.find(problem), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(out));
  fs::path tmp = out;
  EXPECT_FALSE(fs::exists(tmp += ".tmp"));
  const char* bin = std::getenv("MODELSEG_BINARY");
  if (!bin || !fs::exists(bin)) return;  // the CLI half needs the built program (ctest sets it)
  std::string err;
  EXPECT_EQ(run_cli("dataset import-bop --bop " + bop.string() + " --out " + out.string(), err), 2) << err;
  EXPECT_NE(err.find(file), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(BopBadInput, MissingSceneCamera) {
  const fs::path d = copy_of_export("nocam");
  fs::remove(d / "test" / "000001" / "scene_camera.json");
  expect_bad(d, "000001/scene_camera.json", "missing");
}

TEST(BopBadInput, MissingModel) {
  const fs::path d = copy_of_export("nomodel");
  fs::remove(d / "models" / "obj_000003.ply");
  expect_bad(d, "models/obj_000003.ply", "missing");
}

TEST(BopBadInput, PoseWithANonRotation) {
  const fs::path d = copy_of_export("badR");
  const fs::path f = d / "test" / "000001" / "scene_gt.json";
  json gt = read_json(f);
  gt["1"][2]["cam_R_m2c"] = json{1.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 1.0};
  write_json_atomic(f, gt);
  expect_bad(d, "000001/scene_gt.json", "image 1, instance 2: R is not a rotation matrix");
}

TEST(BopBadInput, DepthOfTheWrongSize) {
  const fs::path d = copy_of_export("size");
  write_png_gray16(d / "test" / "000001" / "depth" / "000001.png", 320, 240,
                   std::vector<std::uint16_t>(320 * 240, 9000));
  expect_bad(d, "000001/depth/000001.png", "image is 320 x 240, expected 640 x 480");
}

// Issue 32 item 3: what the import once took silently.
TEST(BopBadInput, EightBitDepthIsRefused) {
  const fs::path d = copy_of_export("depth8");
  write_png_gray8(d / "test" / "000001" / "depth" / "000001.png", 640, 480,
                  std::vector<std::uint8_t>(640 * 480, 90));
  expect_bad(d, "000001/depth/000001.png", "holds 8-bit samples; a BOP depth image is 16-bit");
}

/// simple_01 as a BOP folder whose image gives `depth_scale` in scene_camera.json.
fs::path export_with_depth_scale(const std::string& tag, double depth_scale) {
  const fs::path d = copy_of_export(tag);
  const fs::path f = d / "test" / "000001" / "scene_camera.json";
  json cam = read_json(f);
  cam["1"]["depth_scale"] = depth_scale;
  write_json_atomic(f, cam);
  return d;
}

TEST(BopBadInput, ZeroDepthScaleIsRefused) {
  const fs::path d = export_with_depth_scale("scale0", 0);
  expect_bad(d, "000001/scene_camera.json", "image 1: depth_scale is 0, expected a positive number");
  json c = read_json(d / "camera.json");
  c["depth_scale"] = 0;
  write_json_atomic(d / "camera.json", c);
  expect_bad(d, "camera.json", "camera: depth_scale is 0");
}

TEST(BopBadInput, NoDepthScaleAnywhereIsRefused) {
  const fs::path d = copy_of_export("noscale");
  const fs::path f = d / "test" / "000001" / "scene_camera.json";
  json cam = read_json(f);
  cam["1"].erase("depth_scale");
  write_json_atomic(f, cam);
  fs::remove(d / "camera.json");
  expect_bad(d, "000001/scene_camera.json",
             "image 1: no depth_scale, and " + (d / "camera.json").string() + " is missing");
}

TEST(BopBadInput, GtInfoShorterThanGtIsRefused) {
  const fs::path d = copy_of_export("shortinfo");
  const fs::path f = d / "test" / "000001" / "scene_gt_info.json";
  json info = read_json(f);
  ASSERT_GT(info["1"].size(), 1u);
  info["1"].erase(info["1"].size() - 1);
  write_json_atomic(f, info);
  expect_bad(d, "000001/scene_gt_info.json",
             "image 1: has " + std::to_string(info["1"].size()) + " instance entries");
}

// ---- the JSON files, parsed alone (what fuzz_bop_import runs) ---------------------------------

/// The InputError of `f` ("no error" when there is none).
std::string parse_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

/// A scene of one image with one instance, as export-bop writes it.
BopSceneJson one_image_scene() {
  BopSceneJson s;
  s.camera = json::parse(R"({"1": {"cam_K": [525, 0, 319.5, 0, 525, 239.5, 0, 0, 1], "depth_scale": 0.1}})");
  s.gt = json::parse(
      R"({"1": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [10, -20, 900], "obj_id": 3}]})");
  s.gt_info = json::parse(R"({"1": [{"visib_fract": 0.75, "px_count_visib": 300, "px_count_all": 400}]})");
  s.camera_file = "s/scene_camera.json", s.gt_file = "s/scene_gt.json",
  s.gt_info_file = "s/scene_gt_info.json";
  return s;
}

TEST(BopJson, AValidSceneGivesItsIntrinsicsPosesAndCounts) {
  const std::vector<BopGtImage> images = parse_bop_scene(one_image_scene(), {}, "camera.json");
  ASSERT_EQ(images.size(), 1u);
  EXPECT_EQ(images[0].im_id, 1);
  EXPECT_DOUBLE_EQ(images[0].fx, 525.0);
  EXPECT_DOUBLE_EQ(images[0].cy, 239.5);
  EXPECT_DOUBLE_EQ(images[0].depth_scale, 0.1);
  ASSERT_EQ(images[0].instances.size(), 1u);
  const BopGtInstance& i = images[0].instances[0];
  EXPECT_EQ(i.obj_id, 3);
  EXPECT_NEAR(i.pose.translation().z(), 0.9, 1e-12);  // mm -> m
  EXPECT_DOUBLE_EQ(i.visible_fraction, 0.75);
  EXPECT_EQ(i.visible_pixels, 300);
  EXPECT_EQ(i.unoccluded_pixels, 400);
}

// A number an int cannot hold was cast to int (undefined behaviour: UBSan float-cast-overflow),
// a value of another type escaped as the JSON library's type_error.
TEST(BopJson, NumbersAnIntCannotHoldAndValuesOfTheWrongTypeAreInputErrors) {
  EXPECT_EQ(
      parse_error([] { parse_bop_camera(json::parse(R"({"width": 1e300, "height": 480})"), "camera.json"); }),
      "camera.json: camera: \"width\" is 1e+300, expected a whole number of at least 1");
  EXPECT_EQ(
      parse_error([] { parse_bop_camera(json::parse(R"({"width": 640.5, "height": 480})"), "camera.json"); }),
      "camera.json: camera: \"width\" is 640.5, expected a whole number of at least 1");
  const BopCamera c =
      parse_bop_camera(json::parse(R"({"width": 640.0, "height": 480, "depth_scale": 0.1})"), "camera.json");
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_DOUBLE_EQ(c.depth_scale.value_or(0), 0.1);

  BopSceneJson s = one_image_scene();
  s.gt["1"][0]["obj_id"] = 3e12;
  EXPECT_EQ(parse_error([&] { parse_bop_scene(s, {}, "camera.json"); }),
            "s/scene_gt.json: image 1, instance 0: \"obj_id\" is 3000000000000.0, expected a whole number of "
            "at least 0");
  s = one_image_scene();
  s.camera["1"]["cam_K"][4] = "525";
  EXPECT_EQ(parse_error([&] { parse_bop_scene(s, {}, "camera.json"); }),
            "s/scene_camera.json: image 1: cam_K must be 9 finite numbers");
  s = one_image_scene();
  s.gt_info["1"][0]["px_count_visib"] = "many";
  EXPECT_EQ(parse_error([&] { parse_bop_scene(s, {}, "camera.json"); }),
            "s/scene_gt_info.json: image 1, instance 0: \"px_count_visib\" must be a number");
  s = one_image_scene();
  s.gt_info["1"][0]["px_count_all"] = -4;
  EXPECT_EQ(parse_error([&] { parse_bop_scene(s, {}, "camera.json"); }),
            "s/scene_gt_info.json: image 1, instance 0: \"px_count_all\" is -4, expected a whole number of "
            "at least 0");
  EXPECT_EQ(parse_error([] {
              parse_bop_models_info(json::parse(R"({"1": {"diameter": 5, "symmetries_discrete": 7}})"),
                                    "mi.json");
            }),
            "mi.json: object 1: symmetries_discrete must be a list");
}

// "1" and "01" were both image 1: the image was converted twice, the second overwriting the first.
TEST(BopJson, KeysThatAreNoIdOrTheSameIdAreRefused) {
  BopSceneJson s = one_image_scene();
  s.gt["01"] = s.gt["1"];
  EXPECT_EQ(parse_error([&] { parse_bop_scene(s, {}, "camera.json"); }),
            "s/scene_gt.json: keys \"01\" and \"1\" are the same id 1");
  for (const char* key : {" 1", "+1", "1e2", "", "99999999999"}) {
    s = one_image_scene();
    s.gt[key] = s.gt["1"];
    EXPECT_EQ(parse_error([&] { parse_bop_scene(s, {}, "camera.json"); }),
              "s/scene_gt.json: key \"" + std::string(key) + "\" is not an id (decimal digits)");
  }
  EXPECT_EQ(parse_bop_categories(json::parse(R"({"7": "clutter", "12": "simple"})"), "c.json"),
            (std::map<int, std::string>{{7, "clutter"}, {12, "simple"}}));
}

// The names in bop.json and a category file become folders and files of the imported dataset:
// "../x" wrote outside the output folder; a fractional or huge id was cast to int.
TEST(BopJson, NamesThatAreNoPlainFileNameAndIdsThatAreNoIdsAreRefused) {
  EXPECT_EQ(parse_error([] { parse_bop_categories(json::parse(R"({"1": "../../elsewhere"})"), "c.json"); }),
            "c.json: category of scene 1 \"../../elsewhere\" is not a plain file name (it names files of the "
            "dataset)");
  const auto mapping = [](const std::string& image, const std::string& objects) {
    return json::parse(R"({"dataset": "d", "split": "test", "images": [)" + image + R"(], "objects": )" +
                       objects + "}");
  };
  const std::string good = R"({"scene": "s1", "category": "c", "scene_id": 1, "im_id": 2})";
  const BopIds ids = bop_ids_from_json(mapping(good, R"({"m": 4})"), "bop.json");
  ASSERT_EQ(ids.images.size(), 1u);
  EXPECT_EQ(ids.images[0].im_id, 2);
  EXPECT_EQ(ids.objects.at("m"), 4);
  EXPECT_EQ(parse_error([&] {
              bop_ids_from_json(
                  mapping(R"({"scene": "s1", "category": "..", "scene_id": 1, "im_id": 2})", "{}"),
                  "bop.json");
            }),
            "bop.json: malformed BOP mapping: images[0].category \"..\" is not a plain file name (it names "
            "files of the dataset)");
  EXPECT_EQ(parse_error([&] { bop_ids_from_json(mapping(good, R"({"a/b": 1})"), "bop.json"); }),
            "bop.json: malformed BOP mapping: objects: model name \"a/b\" is not a plain file name (it names "
            "files of the "
            "dataset)");
  EXPECT_EQ(parse_error([&] {
              bop_ids_from_json(
                  mapping(R"({"scene": "s1", "category": "c", "scene_id": 1e300, "im_id": 2})", "{}"),
                  "bop.json");
            }),
            "bop.json: malformed BOP mapping: images[0].scene_id is 1e+300, expected an id (a whole number "
            "from 0)");
  EXPECT_EQ(parse_error([&] { bop_ids_from_json(mapping(good, R"({"m": "4"})"), "bop.json"); }),
            "bop.json: malformed BOP mapping: objects.m is \"4\", expected an id (a whole number from 0)");
  EXPECT_EQ(parse_error([&] { bop_ids_from_json(json::parse("[]"), "bop.json"); }),
            "bop.json: malformed BOP mapping: must be a JSON object");
}

TEST(BopBadInput, ACategoryOutsideTheOutputFolderIsRefusedAndNothingIsWritten) {
  const fs::path d = copy_of_export("escape");
  json ids = read_json(d / "bop.json");
  // The scene would go to OUT.tmp/scenes/<category>/, i.e. beside OUT.
  const std::string escaped = "escaped_" + std::to_string(::getpid());
  ids["images"][0]["category"] = "../../" + escaped;
  write_json_atomic(d / "bop.json", ids);
  expect_bad(d, "bop.json", "images[0].category \"../../" + escaped + "\" is not a plain file name");
  EXPECT_FALSE(fs::exists(fs::temp_directory_path() / escaped));
}

TEST(BopBadInput, ADepthScaleThatPutsPointsBeyondAFloatIsRefused) {
  const fs::path d = export_with_depth_scale("farpoints", 1e300);
  expect_bad(d, "000001/scene_camera.json", "image 1: pixel (");
  expect_bad(d, "000001/scene_camera.json", "lies beyond a float's range (cam_K, depth_scale)");
}

TEST(BopBadInput, OutputFolderInUse) {
  const fs::path out = temp("busy");
  fs::create_directories(out);
  write_text_atomic(out / "keep.txt", "x");
  BopImportOptions o;
  o.bop = fs::path(source_dir());  // never read: the output folder is checked first
  try {
    import_bop_dataset(o, out);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(out.string() + ": output folder exists and is not empty"),
              std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(fs::exists(out / "keep.txt"));
}

}  // namespace
}  // namespace modelseg
