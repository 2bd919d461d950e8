// detections.csv: one row per tag corner, "#cam,t_ns,tag_id,corner,u,v".

#include <array>
#include <iomanip>
#include <locale>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "camnet/io/atomic_file.h"
#include "camnet/io/csv_format.h"
#include "camnet/io/csv_reader.h"
#include "camnet/io/dataset.h"
#include "camnet/io/dataset_layout.h"
#include "io/dataset_files.h"

namespace camnet {

void WriteDetectionsCsv(const std::filesystem::path& file,
                        const std::vector<ImageObservation>& observations) {
  std::string text = std::string(dataset_files::kDetectionsHeader) + "\n";
  for (const ImageObservation& obs : observations) {
    const std::string prefix = FormatInt(obs.cam) + "," + FormatInt(obs.t_ns) + ",";
    for (const TagObservation& tag : obs.tags) {
      for (int k = 0; k < 4; ++k) {
        text += prefix + FormatInt(tag.tag_id) + "," + FormatInt(k) + "," +
                FormatDouble(tag.corners[k].x()) + "," + FormatDouble(tag.corners[k].y()) + "\n";
      }
    }
  }
  WriteFileAtomically(file, text);
}

namespace {

std::string ShortNumber(double value) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << std::setprecision(10) << value;
  return out.str();
}

// Fails unless (u, v) lies in the image (OpenCV convention: pixel centres on integers).
void CheckInsideImage(const CsvReader& csv, int cam, int tag_id, int corner, double u, double v,
                      const std::map<int, KnownImageSize>& image_sizes) {
  const auto it = image_sizes.find(cam);
  if (it == image_sizes.end()) return;
  const ImageSize& size = it->second.size;
  if (u >= -0.5 && u <= size.width - 0.5 && v >= -0.5 && v <= size.height - 0.5) return;
  csv.Fail("corner " + std::to_string(corner) + " of tag " + std::to_string(tag_id) + " at (" +
           ShortNumber(u) + ", " + ShortNumber(v) + ") px lies outside the " +
           std::to_string(size.width) + "x" + std::to_string(size.height) + " image of camera " +
           std::to_string(cam) + " (u in [-0.5, " + ShortNumber(size.width - 0.5) +
           "], v in [-0.5, " + ShortNumber(size.height - 0.5) + "]; size from " +
           it->second.source + ")");
}

}  // namespace

std::vector<ImageObservation> ReadDetectionsCsv(const std::filesystem::path& file,
                                                const std::map<int, KnownImageSize>& image_sizes) {
  CsvReader csv(file, dataset_files::kDetectionsHeader);
  std::vector<ImageObservation> out;
  // (cam, t_ns) pairs already closed, so an image split over distant rows is caught.
  std::set<std::pair<int, std::int64_t>> closed_images;
  std::array<bool, 4> have_corner{};
  std::size_t tag_first_line = 0;

  auto finish_tag = [&](std::size_t line) {
    if (out.empty() || out.back().tags.empty()) return;
    for (int k = 0; k < 4; ++k) {
      if (!have_corner[k]) {
        ThrowFileError(file, line,
                       "tag " + std::to_string(out.back().tags.back().tag_id) +
                           " (starting at line " + std::to_string(tag_first_line) +
                           ") lacks corner " + std::to_string(k));
      }
    }
  };

  while (csv.Next()) {
    csv.ExpectFields(6);
    const int cam = csv.Int(0, "cam");
    const std::int64_t t_ns = csv.Int64(1, "t_ns");
    const int tag_id = csv.Int(2, "tag_id");
    const int corner = csv.Int(3, "corner");
    const double u = csv.Double(4, "u");
    const double v = csv.Double(5, "v");
    if (cam < 0) csv.Fail("cam must be >= 0, got " + std::to_string(cam));
    if (tag_id < 0) csv.Fail("tag_id must be >= 0, got " + std::to_string(tag_id));
    if (corner < 0 || corner > 3) csv.Fail("corner must be 0..3, got " + std::to_string(corner));
    CheckInsideImage(csv, cam, tag_id, corner, u, v, image_sizes);

    const bool same_image = !out.empty() && out.back().cam == cam && out.back().t_ns == t_ns;
    if (!same_image) {
      finish_tag(csv.line() - 1);
      if (!out.empty()) closed_images.emplace(out.back().cam, out.back().t_ns);
      if (closed_images.count({cam, t_ns}) != 0) {
        csv.Fail("rows of image (cam " + std::to_string(cam) + ", t_ns " + std::to_string(t_ns) +
                 ") are not contiguous");
      }
      ImageObservation obs;
      obs.cam = cam;
      obs.t_ns = t_ns;
      out.push_back(std::move(obs));
    }
    ImageObservation& obs = out.back();
    const bool same_tag = !obs.tags.empty() && obs.tags.back().tag_id == tag_id;
    if (!same_tag) {
      finish_tag(csv.line() - 1);
      for (const TagObservation& t : obs.tags) {
        if (t.tag_id == tag_id) {
          csv.Fail("tag " + std::to_string(tag_id) + " appears twice in image (cam " +
                   std::to_string(cam) + ", t_ns " + std::to_string(t_ns) + ")");
        }
      }
      TagObservation tag;
      tag.tag_id = tag_id;
      obs.tags.push_back(tag);
      have_corner.fill(false);
      tag_first_line = csv.line();
    }
    if (have_corner[corner]) {
      csv.Fail("corner " + std::to_string(corner) + " of tag " + std::to_string(tag_id) +
               " repeated");
    }
    have_corner[corner] = true;
    obs.tags.back().corners[corner] = Eigen::Vector2d(u, v);
  }
  finish_tag(csv.line());
  return out;
}

std::vector<ImageObservation> ReadDetectionsCsv(const std::filesystem::path& file) {
  return ReadDetectionsCsv(file, {});
}

}  // namespace camnet
