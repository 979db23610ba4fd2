#pragma once

namespace vertiplan::transcription {

// Receives matrix entries (row, col, value) in a deterministic order, so an
// assembler can record the sparsity once and later overwrite values in place.
class EntrySink {
 public:
  virtual ~EntrySink() = default;
  virtual void Add(int row, int col, double value) = 0;
};

}  // namespace vertiplan::transcription
