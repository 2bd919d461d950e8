// Rendering a run's images into a dataset folder: the files do not depend on
// the thread count, and the records read back through ReadDataset.

#include "camnet/sim/dataset_images.h"

#include <gtest/gtest.h>

#include <unistd.h>
#include <fstream>
#include <sstream>

#include "camnet/sim/simulator.h"
#include "camnet/target/target_config.h"
#include "test_support.h"
#include "thread_starvation.h"

namespace camnet {
namespace {

namespace fs = std::filesystem;

std::string Bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(DatasetImages, SameFilesForAnyThreadCountAndTheyReadBack) {
  const fs::path target_file = testing::SourceDir() / "config" / "target_paper.yaml";
  const TargetModel target = LoadTarget(target_file);
  WorldCamera cam;
  cam.id = 0;
  cam.camera = DefaultWebcam();
  cam.T_world_cam = LookAtPose(Eigen::Vector3d(2.0, 1.5, 2.1), Eigen::Vector3d(2.0, 0.0, 0.49));
  SimulatorOptions options;
  options.calibration.num_images = 4;
  options.calibration.images_per_stop = 1;
  Simulator sim({cam}, target, options, Pose2{0, 0, 0}, 9);
  sim.DriveThrough({{2.0, 0.0}});
  ASSERT_EQ(sim.Calibrate(0), 4);

  const Renderer renderer(target, RenderOptions{});
  const fs::path base = fs::temp_directory_path() / ("camnet_images_" + std::to_string(getpid()));
  fs::remove_all(base);
  const auto one = RenderDatasetImages(base / "one", renderer, sim.cameras(), sim.images(), 1);
  const auto two = RenderDatasetImages(base / "two", renderer, sim.cameras(), sim.images(), 2);
  ASSERT_EQ(one.at(0).size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(one.at(0)[i].file, ImageFileName(one.at(0)[i].t_ns));
    const std::string a = Bytes(base / "one" / "cam0" / "data" / one.at(0)[i].file);
    EXPECT_GT(a.size(), 1000u);
    EXPECT_EQ(a, Bytes(base / "two" / "cam0" / "data" / two.at(0)[i].file));
  }
  Dataset d = sim.MakeDataset("images", target_file);
  d.images = one;
  WriteDataset(base / "one", d);
  const Dataset back = ReadDataset(base / "one");
  ASSERT_EQ(back.images.at(0).size(), 4u);
  EXPECT_EQ(back.images.at(0)[3].t_ns, one.at(0)[3].t_ns);
  fs::remove_all(base);
}

// A render thread the system cannot start was a std::terminate (the pool was destroyed with
// joinable threads); now the running ones stop and the call throws, naming the pool.
TEST(DatasetImages, ARenderThreadThatCannotStartIsAnErrorNotATerminate) {
  if (!testing::kCanStarveThreads) GTEST_SKIP() << "address-space caps do not work under ASan";
  const fs::path target_file = testing::SourceDir() / "config" / "target_paper.yaml";
  const TargetModel target = LoadTarget(target_file);
  WorldCamera cam;
  cam.id = 0;
  cam.camera = DefaultWebcam();
  cam.T_world_cam = LookAtPose(Eigen::Vector3d(2.0, 1.5, 2.1), Eigen::Vector3d(2.0, 0.0, 0.49));
  SimulatorOptions options;
  options.calibration.num_images = 4;
  options.calibration.images_per_stop = 1;
  Simulator sim({cam}, target, options, Pose2{0, 0, 0}, 9);
  sim.DriveThrough({{2.0, 0.0}});
  ASSERT_EQ(sim.Calibrate(0), 4);
  const Renderer renderer(target, RenderOptions{});
  const fs::path base =
      fs::temp_directory_path() / ("camnet_images_starved_" + std::to_string(getpid()));
  fs::remove_all(base);
  EXPECT_THROW(RenderDatasetImages(base, renderer, sim.cameras(), sim.images(), 100000),
               std::invalid_argument);
  bool threw = false;
  {
    testing::ThreadStarvation starve;
    ASSERT_TRUE(starve.active());
    try {
      RenderDatasetImages(base, renderer, sim.cameras(), sim.images(), 200);
    } catch (const std::runtime_error& e) {
      threw = true;
      EXPECT_NE(std::string(e.what()).find("rendering the images: cannot start thread"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_TRUE(threw);
  fs::remove_all(base);
}

}  // namespace
}  // namespace camnet
