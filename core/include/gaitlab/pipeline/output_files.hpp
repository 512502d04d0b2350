// Writing result files so that a run killed at any moment leaves no half-written file:
// each file is written to a temporary name in the same folder, flushed, then renamed.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "gaitlab/plugin/analyser.hpp"

namespace gaitlab {

// A file that has no name until it is complete. It is opened unnamed in its folder
// (O_TMPFILE), so a process killed while writing it leaves nothing behind; publish() flushes
// it and gives it its name, replacing any file of that name. On a file system without
// O_TMPFILE it falls back to a hidden ".NAME.partial" renamed into place (a kill then can
// leave that hidden name behind, never a half file under the real one).
class UnnamedFile {
 public:
  // `path` is the name the file will get; throws std::runtime_error naming it.
  explicit UnnamedFile(std::string path);
  ~UnnamedFile();
  UnnamedFile(const UnnamedFile&) = delete;
  UnnamedFile& operator=(const UnnamedFile&) = delete;

  int fd() const { return fd_; }
  void write(std::string_view content);
  void publish();

 private:
  std::string path_;
  std::string fallback_;  // the named temporary, when O_TMPFILE is not available
  int fd_ = -1;
};

// The folder a run or a study writes into, claimed for as long as this object lives, so
// that no two of them ever write into one folder and no rerun mixes its files with an
// earlier run's:
// - `out_dir` when given: made if missing; refused (InputError naming it) when it holds
//   anything already, or when another process holds its claim;
// - else a new folder parent/STEM_YYYYmmdd-HHMMSS (then -2, -3, ...), made atomically
//   (whoever creates it owns it), so processes started in the same second never share one.
// The claim is an advisory lock (flock) on the folder: a killed process drops it.
class ResultFolder {
 public:
  ResultFolder(const std::string& out_dir, const std::string& parent, const std::string& stem);
  ~ResultFolder();
  ResultFolder(const ResultFolder&) = delete;
  ResultFolder& operator=(const ResultFolder&) = delete;

  const std::string& path() const { return path_; }  // absolute

 private:
  std::string path_;
  int fd_ = -1;
};

// Writes `content` to `path` atomically; throws std::runtime_error naming the file.
void write_file_atomically(const std::string& path, const std::string& content);

// Time series with named channels and units, in rows at the record rate.
class TimeSeries {
 public:
  int declare(const std::string& name, const std::string& unit);
  void set(int channel, double value) { row_.at(static_cast<std::size_t>(channel)) = value; }
  void commit_row();  // appends the current values as one row; values carry over
  std::size_t rows() const { return data_.size() / std::max<std::size_t>(1, names_.size()); }
  std::size_t channels() const { return names_.size(); }
  const std::vector<std::string>& names() const { return names_; }
  const std::string& unit(std::size_t channel) const { return units_.at(channel); }
  std::vector<double> column(std::size_t channel) const;
  // Adds channels computed from the finished rows (filtered copies): one value per row each.
  void append_columns(const std::vector<std::string>& names, const std::vector<std::string>& units,
                      const std::vector<std::vector<double>>& columns);
  // CSV: a header of "name[unit]" cells, then one line per row, numbers round-trip exact.
  std::string to_csv() const;

 private:
  std::vector<std::string> names_;
  std::vector<std::string> units_;
  std::vector<double> row_;
  std::vector<double> data_;
};

// A CSV cell: quoted (quotes doubled) when it holds a comma, a quote or a newline.
std::string csv_cell(const std::string& s);

// events.csv: time, type, subject, detail.
std::string events_to_csv(const std::vector<Event>& events);

}  // namespace gaitlab
