// camera_moves.csv of a results folder (camnet/io/results.h): one row per camera the pipeline
// found moved, with the evidence (camnet/pipeline/pipeline_options.h, move_window).

#include <string>

#include "camnet/io/atomic_file.h"
#include "camnet/io/csv_format.h"
#include "camnet/io/csv_reader.h"
#include "camnet/io/results.h"

namespace camnet {

void WriteCameraMovesCsv(const std::filesystem::path& path,
                         const std::vector<CameraMoveReport>& moves) {
  std::string text = std::string(results_files::kCameraMovesHeader) + "\n";
  for (const CameraMoveReport& m : moves) {
    text += FormatInt(m.cam) + "," + FormatInt(m.new_cam) + "," + FormatInt(m.t_onset_ns) + "," +
            FormatInt(m.t_detected_ns) + "," + FormatInt(m.window) + "," + FormatInt(m.gated);
    text += ',';
    text += FormatDouble(m.median_chi2);
    text += "\n";
  }
  WriteFileAtomically(path, text);
}

std::vector<CameraMoveReport> ReadCameraMovesCsv(const std::filesystem::path& path) {
  CsvReader csv(path, results_files::kCameraMovesHeader);
  std::vector<CameraMoveReport> out;
  while (csv.Next()) {
    csv.ExpectFields(7);
    CameraMoveReport m;
    m.cam = csv.Int(0, "cam");
    m.new_cam = csv.Int(1, "new_cam");
    m.t_onset_ns = csv.Int64(2, "t_onset_ns");
    m.t_detected_ns = csv.Int64(3, "t_detected_ns");
    m.window = csv.Int(4, "window");
    m.gated = csv.Int(5, "gated");
    m.median_chi2 = csv.Double(6, "median_chi2");
    if (m.new_cam == m.cam) csv.Fail("new_cam must differ from cam");
    if (m.t_onset_ns > m.t_detected_ns) csv.Fail("t_onset_ns is after t_detected_ns");
    if (!(m.window >= 1 && m.gated >= 1 && m.gated <= m.window)) {
      csv.Fail("need 1 <= gated <= window");
    }
    if (!(m.median_chi2 >= 0.0)) csv.Fail("median_chi2 must be >= 0");
    out.push_back(m);
  }
  return out;
}

}  // namespace camnet
