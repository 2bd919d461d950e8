#include "camnet/io/event_stream.h"

#include <algorithm>
#include <ostream>
#include <stdexcept>

#include "camnet/config/config_error.h"
#include "camnet/io/csv_format.h"
#include "camnet/io/dataset_layout.h"

namespace camnet {
namespace {

std::string TrimSpaces(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return std::string(s);
}

std::vector<std::string> Split(std::string_view text) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    fields.push_back(TrimSpaces(
        text.substr(start, comma == std::string_view::npos ? text.npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

}  // namespace

EventStreamParser::EventStreamParser(std::string source_name) : source_(std::move(source_name)) {}

void EventStreamParser::Fail(const std::string& message) const {
  throw ConfigError(source_ + ":" + std::to_string(line_) + ": " + message);
}

void EventStreamParser::CheckTime(std::int64_t t_ns, const char* what) {
  if (t_ns < 0) Fail(std::string(what) + ": t_ns must be >= 0, got " + std::to_string(t_ns));
  if (t_latest_ns_ && t_ns < *t_latest_ns_) {
    Fail(std::string(what) + " at " + std::to_string(t_ns) + " ns: time goes backwards (latest " +
         std::to_string(*t_latest_ns_) + " ns)");
  }
  t_latest_ns_ = t_ns;
}

std::optional<std::string> EventStreamParser::CloseImage(std::vector<StreamEvent>* out) {
  if (!image_) return std::nullopt;
  StreamEvent event = std::move(*image_);
  image_.reset();
  ImageObservation& obs = event.detections;
  closed_images_.emplace(obs.cam, obs.t_ns);
  std::optional<std::string> error;
  for (int k = 0; k < 4 && !error; ++k) {
    if (!have_corner_[k]) {
      error = source_ + ":" + std::to_string(tag_line_) + ": tag " +
              std::to_string(obs.tags.back().tag_id) + " of image (cam " + std::to_string(obs.cam) +
              ", t_ns " + std::to_string(obs.t_ns) + ") lacks corner " + std::to_string(k);
      obs.tags.pop_back();
    }
  }
  if (!obs.tags.empty()) out->push_back(std::move(event));
  return error;
}

void EventStreamParser::Line(std::string_view text, std::vector<StreamEvent>* events) {
  ++line_;
  std::vector<StreamEvent>& out = *events;
  const std::string line = TrimSpaces(text);
  const std::vector<std::string> f = Split(line);
  const std::string& kind = f.front();
  const bool detection_row = kind == "detection";
  // An error of the image this line closes is reported after the line itself is read.
  std::optional<std::string> close_error;
  if (!detection_row) close_error = CloseImage(&out);
  try {
    Read(line, f, &out, &close_error);
  } catch (const ConfigError& e) {
    if (!close_error) throw;
    throw ConfigError(*close_error + "; " + e.what());
  }
  if (close_error) throw ConfigError(*close_error);
}

void EventStreamParser::Read(const std::string& line, const std::vector<std::string>& f,
                             std::vector<StreamEvent>* events,
                             std::optional<std::string>* close_error) {
  std::vector<StreamEvent>& out = *events;
  const std::string& kind = f.front();
  const bool detection_row = kind == "detection";
  if (line.empty() || line.front() == '#') return;

  auto expect = [&](std::size_t n, const char* format) {
    if (f.size() != n) {
      Fail("'" + kind + "' needs " + std::to_string(n - 1) + " fields (" + format + "), got " +
           std::to_string(f.size() - 1));
    }
  };
  auto integer = [&](std::size_t i, const char* name) {
    std::int64_t v = 0;
    if (!ParseInt64(f[i], &v))
      Fail(std::string(name) + ": expected an integer, got '" + f[i] + "'");
    return v;
  };
  auto number = [&](std::size_t i, const char* name) {
    double v = 0.0;
    if (!ParseDouble(f[i], &v)) {
      Fail(std::string(name) + ": expected a finite number, got '" + f[i] + "'");
    }
    return v;
  };
  auto camera = [&](std::size_t i) {
    const std::int64_t cam = integer(i, "cam");
    if (cam < 0 || cam > 1000000) Fail("cam must be in 0..1000000, got " + f[i]);
    return static_cast<int>(cam);
  };

  StreamEvent event;
  event.line = line_;
  if (kind == "odometry") {
    expect(5, "t_ns,dx,dy,dtheta");
    event.kind = StreamEvent::Kind::kOdometry;
    event.odometry.t_ns = integer(1, "t_ns");
    event.odometry.increment = Pose2{number(2, "dx"), number(3, "dy"), number(4, "dtheta")};
    CheckTime(event.odometry.t_ns, "odometry");
  } else if (kind == "image") {
    expect(4, "cam,t_ns,file");
    event.kind = StreamEvent::Kind::kImage;
    event.cam = camera(1);
    event.t_ns = integer(2, "t_ns");
    event.file = f[3];
    if (event.file.empty()) Fail("image: the file name is empty");
    CheckTime(event.t_ns, "image");
  } else if (kind == "map" || kind == "solve") {
    expect(1, "no fields");
    event.kind = kind == "map" ? StreamEvent::Kind::kMapRequest : StreamEvent::Kind::kSolveRequest;
  } else if (detection_row) {
    expect(7, "cam,t_ns,tag_id,corner,u,v");
    const int cam = camera(1);
    const std::int64_t t_ns = integer(2, "t_ns");
    const std::int64_t tag_id = integer(3, "tag_id");
    const std::int64_t corner = integer(4, "corner");
    const Eigen::Vector2d uv(number(5, "u"), number(6, "v"));
    if (tag_id < 0 || tag_id > 1000000) Fail("tag_id must be in 0..1000000, got " + f[3]);
    if (corner < 0 || corner > 3) Fail("corner must be 0..3, got " + f[4]);
    const bool same_image =
        image_ && image_->detections.cam == cam && image_->detections.t_ns == t_ns;
    if (!same_image) {
      *close_error = CloseImage(&out);
      if (closed_images_.count({cam, t_ns}) != 0) {
        Fail("rows of image (cam " + std::to_string(cam) + ", t_ns " + std::to_string(t_ns) +
             ") are not together");
      }
      CheckTime(t_ns, "detection");
      image_ = StreamEvent{};
      image_->kind = StreamEvent::Kind::kDetections;
      image_->line = line_;
      image_->detections.cam = cam;
      image_->detections.t_ns = t_ns;
    }
    ImageObservation& obs = image_->detections;
    if (obs.tags.empty() || obs.tags.back().tag_id != tag_id) {
      if (!obs.tags.empty()) {
        for (int k = 0; k < 4; ++k) {
          if (!have_corner_[k]) {
            Fail("tag " + std::to_string(obs.tags.back().tag_id) + " (from line " +
                 std::to_string(tag_line_) + ") lacks corner " + std::to_string(k));
          }
        }
      }
      for (const TagObservation& t : obs.tags) {
        if (t.tag_id == tag_id) {
          Fail("tag " + std::to_string(tag_id) + " appears twice in image (cam " +
               std::to_string(cam) + ", t_ns " + std::to_string(t_ns) + ")");
        }
      }
      TagObservation tag;
      tag.tag_id = static_cast<int>(tag_id);
      obs.tags.push_back(tag);
      have_corner_.fill(false);
      tag_line_ = line_;
    }
    if (have_corner_[corner]) {
      Fail("corner " + std::to_string(corner) + " of tag " + std::to_string(tag_id) + " repeated");
    }
    have_corner_[corner] = true;
    obs.tags.back().corners[corner] = uv;
    return;
  } else {
    Fail("unknown event '" + kind + "' (expected odometry, image, detection, map or solve)");
  }
  out.push_back(std::move(event));
}

void EventStreamParser::Finish(std::vector<StreamEvent>* events) {
  if (const auto error = CloseImage(events)) throw ConfigError(*error);
}

std::string OdometryEventLine(const OdometryRecord& r) {
  return "odometry," + FormatInt(r.t_ns) + "," + FormatDouble(r.increment.x) + "," +
         FormatDouble(r.increment.y) + "," + FormatDouble(r.increment.theta) + "\n";
}

std::string ImageEventLine(int cam, std::int64_t t_ns, const std::string& file) {
  return "image," + FormatInt(cam) + "," + FormatInt(t_ns) + "," + file + "\n";
}

std::string DetectionEventLines(const ImageObservation& obs) {
  std::string out;
  for (const TagObservation& tag : obs.tags) {
    for (int k = 0; k < 4; ++k) {
      out += "detection," + FormatInt(obs.cam) + "," + FormatInt(obs.t_ns) + "," +
             FormatInt(tag.tag_id) + "," + FormatInt(k) + "," + FormatDouble(tag.corners[k].x()) +
             "," + FormatDouble(tag.corners[k].y()) + "\n";
    }
  }
  return out;
}

void WriteDatasetEvents(const Dataset& dataset, const std::filesystem::path& dataset_dir,
                        bool images, std::ostream& out) {
  // (time, then odometry before the cameras, then camera id, then order) for every line.
  struct Item {
    std::int64_t t_ns;
    int order;  // -1 odometry, else the camera
    std::size_t index;
  };
  std::vector<Item> items;
  for (std::size_t i = 0; i < dataset.odometry.size(); ++i) {
    items.push_back({dataset.odometry[i].t_ns, -1, i});
  }
  std::vector<std::pair<int, const ImageRecord*>> image_records;
  if (images) {
    for (const auto& [cam, records] : dataset.images) {
      for (const ImageRecord& r : records) {
        items.push_back({r.t_ns, cam, image_records.size()});
        image_records.emplace_back(cam, &r);
      }
    }
    if (image_records.empty()) {
      throw std::invalid_argument("dataset '" + dataset.name + "' has no images");
    }
  } else {
    if (!dataset.detections) {
      throw std::invalid_argument("dataset '" + dataset.name + "' has no detections.csv");
    }
    for (std::size_t i = 0; i < dataset.detections->size(); ++i) {
      const ImageObservation& obs = (*dataset.detections)[i];
      items.push_back({obs.t_ns, obs.cam, i});
    }
  }
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
    return a.t_ns != b.t_ns ? a.t_ns < b.t_ns : a.order < b.order;
  });
  for (const Item& item : items) {
    if (item.order < 0) {
      out << OdometryEventLine(dataset.odometry[item.index]);
    } else if (images) {
      const auto& [cam, record] = image_records[item.index];
      out << ImageEventLine(cam, record->t_ns, ImagePath(dataset_dir, cam, *record).string());
    } else {
      out << DetectionEventLines((*dataset.detections)[item.index]);
      out << "\n";  // ends the image, so a live reader takes it at once
    }
  }
}

}  // namespace camnet
