// innovations.csv of a results folder (camnet/io/results.h): one row per detection the
// back-end was given, with its gating decision, chi-square and (whitened) innovation.

#include <cmath>
#include <limits>
#include <string>

#include "camnet/io/atomic_file.h"
#include "camnet/io/csv_format.h"
#include "camnet/io/csv_reader.h"
#include "camnet/io/results.h"
#include "io/dataset_files.h"

namespace camnet {
namespace {

constexpr const char* kNan = "nan";

// NaN is a legitimate value here (a back-end without online innovations).
std::string FormatOrNan(double v) {
  if (std::isnan(v)) return kNan;
  return FormatDouble(v);
}

double ParseOrNan(const CsvReader& csv, std::size_t i, const char* name) {
  const std::string& text = csv.String(i, name);
  if (text == kNan) return std::numeric_limits<double>::quiet_NaN();
  return csv.Double(i, name);
}

}  // namespace

void WriteInnovationsCsv(const std::filesystem::path& path,
                         const std::vector<InnovationRecord>& innovations) {
  std::string text = std::string(results_files::kInnovationsHeader) + "\n";
  for (const InnovationRecord& r : innovations) {
    if (std::isinf(r.chi2) || (r.chi2 < 0.0)) {
      throw std::invalid_argument("WriteInnovationsCsv: chi2 of camera " + std::to_string(r.cam) +
                                  " at t_ns " + std::to_string(r.t_ns) + " is " +
                                  std::to_string(r.chi2));
    }
    text += FormatInt(r.cam) + "," + FormatInt(r.t_ns) + "," + (r.accepted ? "1" : "0") + "," +
            FormatOrNan(r.chi2);
    for (int i = 0; i < 6; ++i) {
      if (std::isinf(r.innovation[i]) || std::isinf(r.whitened_innovation[i])) {
        throw std::invalid_argument("WriteInnovationsCsv: infinite innovation of camera " +
                                    std::to_string(r.cam));
      }
      // Appended piecewise: GCC 12 warns (-Wrestrict, a false positive) on "," + std::string.
      text += ',';
      text += FormatOrNan(r.innovation[i]);
    }
    for (int i = 0; i < 6; ++i) {
      text += ',';
      text += FormatOrNan(r.whitened_innovation[i]);
    }
    text += "\n";
  }
  WriteFileAtomically(path, text);
}

std::vector<InnovationRecord> ReadInnovationsCsv(const std::filesystem::path& path) {
  static const char* kNames[12] = {"r_x", "r_y", "r_z", "r_rx", "r_ry", "r_rz",
                                   "w_0", "w_1", "w_2", "w_3",  "w_4",  "w_5"};
  CsvReader csv(path, results_files::kInnovationsHeader);
  std::vector<InnovationRecord> out;
  while (csv.Next()) {
    csv.ExpectFields(16);
    InnovationRecord r;
    r.cam = csv.Int(0, "cam");
    r.t_ns = csv.Int64(1, "t_ns");
    const int accepted = csv.Int(2, "accepted");
    if (accepted != 0 && accepted != 1) csv.Fail("field 3 (accepted): expected 0 or 1");
    r.accepted = accepted == 1;
    r.chi2 = ParseOrNan(csv, 3, "chi2");
    if (r.chi2 < 0.0) csv.Fail("field 4 (chi2): must be >= 0");
    for (int i = 0; i < 6; ++i) r.innovation[i] = ParseOrNan(csv, 4 + i, kNames[i]);
    for (int i = 0; i < 6; ++i) r.whitened_innovation[i] = ParseOrNan(csv, 10 + i, kNames[6 + i]);
    if (!out.empty() && r.t_ns < out.back().t_ns) {
      csv.Fail("t_ns " + std::to_string(r.t_ns) + " is before the previous row's");
    }
    out.push_back(r);
  }
  return out;
}

}  // namespace camnet
