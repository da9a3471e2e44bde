#include "pipelines/compress/study.hpp"

namespace pipelines {

const StudyReference& source_study() {
  static const StudyReference s{
      "the source study's DEM confined compression of graded coal gangue (2 kg, Talbol n = 0.4, "
      "120 mm steel drum, 60 mm circular indenter; its stress-strain curve and Table 4)",
      {{0.1e6, 0.046}, {1.1e6, 0.078}, {1.78e6, 0.122}, {3.7e6, 0.173}},
      {{0.1e6, 6628}, {3.7e6, 13571}},
      {{0.1e6, 466}, {3.7e6, 4679}},
      {{0.1e6, 1290}, {3.7e6, 23600}},
      0.0378,
      0.004,
      0.11,
      0.18};
  return s;
}

}  // namespace pipelines
