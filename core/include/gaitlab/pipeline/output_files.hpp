// Writing result files so that a run killed at any moment leaves no half-written file:
// each file is written to a temporary name in the same folder, flushed, then renamed.
#pragma once

#include <cstddef>
#include <memory>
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
  std::size_t written_ = 0;          // bytes
  std::size_t writeback_start_ = 0;  // the first byte whose write to disk is not yet started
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

// A run's time series: named channels with units, in rows at the record rate, streamed to
// its CSV file as the rows come, so memory stays flat in the run's length. The rows are
// formatted and written on a thread of the series' own (the step loop only copies them), in
// order, so the file's bytes are the same as written inline. Only the channels asked for
// with keep() (what a filter needs) are also held in memory, one value per row.
// The file is written unnamed (UnnamedFile) and named by write_csv(). Columns computed at
// the end (filtered copies) are announced before the first row: then the rows go to an
// unnamed scratch file first, and write_csv() appends the columns to each row.
class TimeSeries {
 public:
  // `csv_path`: the file; empty: the rows are counted and kept channels kept, not written.
  explicit TimeSeries(std::string csv_path = {});
  ~TimeSeries();
  TimeSeries(const TimeSeries&) = delete;
  TimeSeries& operator=(const TimeSeries&) = delete;

  int declare(const std::string& name, const std::string& unit);
  void set(int channel, double value) { row_.at(static_cast<std::size_t>(channel)) = value; }
  // Before the first row: hold this channel's values in memory for column().
  void keep(std::size_t channel);
  // Before the first row: the columns write_csv() will append, after the declared ones.
  void announce_appended(std::vector<std::string> names, std::vector<std::string> units);
  void commit_row();  // appends the current values as one row; values carry over
  std::size_t rows() const { return rows_; }
  std::size_t channels() const { return names_.size(); }
  const std::vector<std::string>& names() const { return names_; }
  const std::string& unit(std::size_t channel) const { return units_.at(channel); }
  // A kept channel's values, one per row; throws std::logic_error for one not kept.
  const std::vector<double>& column(std::size_t channel) const;
  // Frees a kept channel's values (once its filtered copy is made).
  void release(std::size_t channel);

  // Rows are written as they come to NAME.partial.csv (partial_csv_path), which this renames
  // to NAME.csv when no column is appended, or reads back and removes when one is.
  // Completes and names the CSV: a header of "name[unit]" cells, then one line per row,
  // numbers round-trip exact, each line followed by the announced columns' values
  // (`appended`: one column per announced name, one value per row). Throws
  // std::runtime_error naming the file. Call once, after the last row.
  void write_csv(const std::vector<std::vector<double>>& appended);

 private:
  class RowWriter;  // the thread that formats and writes the rows
  void start_writer();
  std::string header() const;

  std::string csv_path_;
  std::vector<std::string> names_;
  std::vector<std::string> units_;
  std::vector<std::string> appended_names_, appended_units_;
  std::vector<double> row_;
  std::vector<int> kept_index_;  // per channel: its index in kept_, or -1
  std::vector<std::vector<double>> kept_;
  std::size_t rows_ = 0;
  std::vector<double> batch_;           // rows not yet handed to the writer
  std::string declared_header() const;  // header(), without the appended columns
  std::unique_ptr<RowWriter> writer_;   // from the first row to write_csv()
  std::string partial_path_;            // NAME.partial.csv: the rows as they are recorded
  std::size_t header_bytes_ = 0;        // its header's
  int scratch_fd_ = -1;                 // open on it
};

// The file a time series' rows are written to while it is recorded (NAME.partial.csv for
// NAME.csv); a run killed outright leaves it.
std::string partial_csv_path(const std::string& csv_path);

// A CSV cell: quoted (quotes doubled) when it holds a comma, a quote or a newline.
std::string csv_cell(const std::string& s);

// events.csv: time, type, subject, detail, then a column per number the events carry
// (Event::values), headed NAME[UNIT], empty in the rows of the events without it.
std::string events_to_csv(const std::vector<Event>& events);

}  // namespace gaitlab
