// What the time-averaged layer fields give at the end of their window
// (LayerFields::result): named arrays with their shape and units, and
// scalar attributes. Plain host data, so output (src/io) writes it without
// knowing how it was measured.
#pragma once
#include <map>
#include <string>
#include <vector>

namespace tumbler {

struct FieldArray {
  std::vector<double> data;
  std::vector<unsigned long long> dims;
  std::string units;
};

struct FieldsResult {
  std::map<std::string, FieldArray> arrays;
  std::map<std::string, double> attrs;
};

}  // namespace tumbler
