// `tumbler extend RUN|CHECKPOINT --copies K --out DIR`: a checkpoint of a K
// times longer periodic tumbler made of K copies of a saved bed laid end to
// end (state/extend.hpp), which `tumbler run --restart DIR` continues.
#pragma once
#include <string>

namespace tumbler {

struct ExtendOptions {
  std::string from;  // a checkpoint, or a run directory (its newest valid checkpoint)
  int copies = 0;
  std::string out_dir;
  bool force = false;
};

int extend_command(const ExtendOptions& opt);

}  // namespace tumbler
