#include "gaitlab/pipeline/output_files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <ctime>
#include <deque>
#include <exception>
#include <filesystem>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "gaitlab/common/diagnostics.hpp"
#include "gaitlab/common/format.hpp"

namespace fs = std::filesystem;

namespace gaitlab {

namespace {
std::runtime_error file_error(const std::string& path, const std::string& what) {
  return std::runtime_error(path + ": " + what + ": " + std::strerror(errno));
}
// ".NAME<suffix>" (appended piece by piece: GCC 12 warns falsely on "." + string).
std::string hidden_name(const std::string& path, const std::string& suffix) {
  std::string name(1, '.');
  name += fs::path(path).filename().string();
  name += suffix;
  return name;
}
void write_all(int fd, std::string_view content, const std::string& path) {
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw file_error(path, "write failed");
    }
    done += static_cast<std::size_t>(n);
  }
}
// A file with no name in the folder of `path` (O_TMPFILE, opened with `access`), or, on a
// file system without O_TMPFILE, the hidden ".NAME<suffix>" beside it, whose name is then
// returned in `fallback`. Throws naming `path`.
int open_unnamed(const std::string& path, int access, mode_t mode, const std::string& suffix,
                 std::string& fallback) {
  fs::path folder = fs::path(path).parent_path();
  if (folder.empty()) folder = ".";
  int fd = ::open(folder.c_str(), O_TMPFILE | access | O_CLOEXEC, mode);
  if (fd < 0 && (errno == EOPNOTSUPP || errno == EISDIR || errno == EINVAL)) {
    fallback = (folder / hidden_name(path, suffix)).string();
    fd = ::open(fallback.c_str(), access | O_CREAT | O_TRUNC | O_CLOEXEC, mode);
  }
  if (fd < 0) throw file_error(path, "cannot be written");
  return fd;
}
}  // namespace

UnnamedFile::UnnamedFile(std::string path) : path_(std::move(path)) {
  fd_ = open_unnamed(path_, O_WRONLY, 0644, ".partial", fallback_);
}

UnnamedFile::~UnnamedFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!fallback_.empty()) ::unlink(fallback_.c_str());
}

void UnnamedFile::write(std::string_view content) {
  write_all(fd_, content, path_);
  written_ += content.size();
  // A big file (a long run's time series) is sent to the disk as it grows, not all at once
  // by publish()'s fsync: with the default dirty-page limits of a machine with a lot of
  // memory nothing would be written back before that fsync, so the disk's work would follow
  // the formatting instead of going on beside it. Only a hint: an error here shows again at
  // fsync, where it counts.
  constexpr std::size_t kWritebackBytes = std::size_t{8} << 20;
  if (written_ - writeback_start_ >= kWritebackBytes) {
    ::sync_file_range(fd_, static_cast<off_t>(writeback_start_),
                      static_cast<off_t>(written_ - writeback_start_), SYNC_FILE_RANGE_WRITE);
    writeback_start_ = written_;
  }
}

void UnnamedFile::publish() {
  // fsync before naming: otherwise a crash can leave the name pointing at empty data.
  if (::fsync(fd_) != 0) throw file_error(path_, "cannot be flushed");
  if (!fallback_.empty()) {
    if (::rename(fallback_.c_str(), path_.c_str()) != 0)
      throw file_error(path_, "cannot be renamed into place");
    fallback_.clear();
    return;
  }
  // An O_TMPFILE file is named through /proc (linkat with AT_EMPTY_PATH needs a
  // capability). linkat does not replace, so an existing name is replaced by a rename of a
  // second, hidden link: the file is complete under either name at every moment.
  const std::string self = "/proc/self/fd/" + std::to_string(fd_);
  if (::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, path_.c_str(), AT_SYMLINK_FOLLOW) == 0) return;
  if (errno != EEXIST) throw file_error(path_, "cannot be named");
  const std::string hidden =
      (fs::path(path_).parent_path() /
       hidden_name(path_, std::string(1, '.').append(std::to_string(::getpid())).append(".new")))
          .string();
  ::unlink(hidden.c_str());
  if (::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, hidden.c_str(), AT_SYMLINK_FOLLOW) != 0)
    throw file_error(path_, "cannot be named");
  if (::rename(hidden.c_str(), path_.c_str()) != 0) {
    ::unlink(hidden.c_str());
    throw file_error(path_, "cannot be renamed into place");
  }
}

namespace {

// Locks `folder` for this process, or says why not (another process holds it).
int claim(const std::string& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw file_error(folder, "cannot open the run folder");
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    throw InputError(SourceLocation{folder, 0, 0}, "--out",
                     "another run is writing into this folder; give each run its own --out");
  }
  return fd;
}

// What `folder` already holds, as a short list for a message ("" when empty). A hidden
// ".NAME.partial" (the fallback of UnnamedFile where O_TMPFILE is missing, as a study's
// run.log is before its run ends) is no result and does not count.
std::string contents(const std::string& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name.front() == '.' && name.ends_with(".partial")) continue;
    names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  std::string list;
  for (std::size_t i = 0; i < names.size() && i < 3; ++i) list += (i ? ", " : "") + names[i];
  if (names.size() > 3) list += ", ... (" + std::to_string(names.size()) + " entries)";
  return list;
}

}  // namespace

ResultFolder::ResultFolder(const std::string& out_dir, const std::string& parent,
                           const std::string& stem) {
  if (!out_dir.empty()) {
    path_ = fs::absolute(out_dir).lexically_normal().string();
    std::error_code ec;
    if (fs::exists(path_, ec) && !fs::is_directory(path_, ec)) {
      throw InputError(SourceLocation{path_, 0, 0}, "--out", "is a file, not a folder");
    }
    fs::create_directories(path_);
    fd_ = claim(path_);
    // Checked once the claim is held: a run that finished a moment ago has left its files.
    if (const std::string held = contents(path_); !held.empty()) {
      ::close(fd_);
      fd_ = -1;
      throw InputError(SourceLocation{path_, 0, 0}, "--out",
                       "the folder is not empty (it holds " + held +
                           "); a run never mixes its files with another's: give --out a new "
                           "folder, or remove this one");
    }
    return;
  }
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
  fs::create_directories(parent);
  std::string name = stem;  // appended piece by piece: GCC 12 warns falsely on "-" + string
  name += '_';
  name += stamp;
  const fs::path base = fs::absolute(fs::path(parent) / name).lexically_normal();
  fs::path folder = base;
  // create_directory is false when the folder exists: whoever made it first owns it.
  for (int n = 2; !fs::create_directory(folder); ++n) {
    folder = base;
    folder += '-';
    folder += std::to_string(n);
  }
  path_ = folder.string();
  fd_ = claim(path_);
}

ResultFolder::~ResultFolder() {
  if (fd_ >= 0) ::close(fd_);  // closing drops the lock
}

void write_file_atomically(const std::string& path, const std::string& content) {
  UnnamedFile file(path);
  file.write(content);
  file.publish();
}

namespace {

constexpr std::size_t kFlushBytes = std::size_t{1} << 20;
// Rows in batches of about 64 KiB; at most 32 MiB of them waiting, so a slow disk holds the
// step loop back rather than filling memory.
constexpr std::size_t kBatchBytes = std::size_t{64} << 10;
constexpr std::size_t kMaxQueuedValues = (std::size_t{32} << 20) / sizeof(double);

}  // namespace

class TimeSeries::RowWriter {
 public:
  RowWriter(std::size_t channels, std::function<void(std::string_view)> sink)
      : channels_(channels), sink_(std::move(sink)), thread_([this] { run(); }) {}

  // A run that ends without write_csv() (it threw): what is still queued is dropped.
  ~RowWriter() {
    if (!thread_.joinable()) return;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      queue_.clear();
      closing_ = true;
    }
    wake_.notify_one();
    thread_.join();
  }
  RowWriter(const RowWriter&) = delete;
  RowWriter& operator=(const RowWriter&) = delete;

  // Whole rows, one after another; rethrows the writer's failure (a full disk) at once.
  void push(std::vector<double>&& rows) {
    std::unique_lock<std::mutex> lock(mutex_);
    room_.wait(lock, [&] { return queued_values_ < kMaxQueuedValues || error_; });
    if (error_) std::rethrow_exception(error_);
    queued_values_ += rows.size();
    queue_.push_back(std::move(rows));
    lock.unlock();
    wake_.notify_one();
  }

  // Writes everything pushed and stops; rethrows the writer's failure.
  void finish() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      closing_ = true;
    }
    wake_.notify_one();
    thread_.join();
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void run() {
    // The rows' text, formatted in place: room for a whole row is there before it is written.
    std::vector<char> text(kFlushBytes + channels_ * (kMaxNumberChars + 1));
    std::size_t used = 0;
    while (true) {
      std::vector<double> rows;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return closing_ || !queue_.empty(); });
        if (queue_.empty()) break;
        rows = std::move(queue_.front());
        queue_.pop_front();
        queued_values_ -= rows.size();
        if (error_) continue;  // failed: the rest is dropped
      }
      room_.notify_one();
      try {
        for (std::size_t i = 0; i < rows.size(); i += channels_) {
          char* end = text.data() + used;
          for (std::size_t c = 0; c < channels_; ++c) {
            end = write_number(end, rows[i + c]);
            *end++ = ',';
          }
          end[-1] = '\n';
          used = static_cast<std::size_t>(end - text.data());
          if (used >= kFlushBytes) {
            sink_(std::string_view(text.data(), used));
            used = 0;
          }
        }
        // Each batch to the file once formatted: a run killed outright keeps every batch
        // the writer had (timeseries.partial.csv), not only whole megabytes of them.
        if (used > 0) {
          sink_(std::string_view(text.data(), used));
          used = 0;
        }
      } catch (...) {
        fail();
      }
    }
    try {
      if (!error_ && used > 0) sink_(std::string_view(text.data(), used));
    } catch (...) {
      fail();
    }
  }

  void fail() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      error_ = std::current_exception();
    }
    room_.notify_all();
  }

  const std::size_t channels_;
  const std::function<void(std::string_view)> sink_;
  std::mutex mutex_;
  std::condition_variable wake_, room_;
  std::deque<std::vector<double>> queue_;
  std::size_t queued_values_ = 0;
  bool closing_ = false;
  std::exception_ptr error_;
  std::thread thread_;  // last: started once everything it uses is made
};

TimeSeries::TimeSeries(std::string csv_path) : csv_path_(std::move(csv_path)) {}

TimeSeries::~TimeSeries() {
  writer_.reset();  // before the files it writes to
  if (scratch_fd_ >= 0) ::close(scratch_fd_);
}

int TimeSeries::declare(const std::string& name, const std::string& unit) {
  if (rows_ > 0) throw std::logic_error("channel '" + name + "' declared after the first row");
  for (const std::string& n : names_) {
    if (n == name) throw std::invalid_argument("channel '" + name + "' is declared twice");
  }
  names_.push_back(name);
  units_.push_back(unit);
  row_.push_back(0.0);
  kept_index_.push_back(-1);
  return static_cast<int>(names_.size() - 1);
}

void TimeSeries::keep(std::size_t channel) {
  if (rows_ > 0) throw std::logic_error("channel kept after the first row");
  if (kept_index_.at(channel) >= 0) return;
  kept_index_[channel] = static_cast<int>(kept_.size());
  kept_.emplace_back();
}

void TimeSeries::announce_appended(std::vector<std::string> names, std::vector<std::string> units) {
  if (rows_ > 0) throw std::logic_error("appended columns announced after the first row");
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (std::find(names_.begin(), names_.end(), names[k]) != names_.end() ||
        std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(k), names[k]) !=
            names.begin() + static_cast<std::ptrdiff_t>(k)) {
      throw std::invalid_argument("channel '" + names[k] + "' is declared twice");
    }
  }
  appended_names_ = std::move(names);
  appended_units_ = std::move(units);
}

std::string TimeSeries::declared_header() const {
  std::string out;
  for (std::size_t c = 0; c < names_.size(); ++c) {
    if (c > 0) out += ',';
    out += names_[c] + '[' + units_[c] + ']';
  }
  return out + '\n';
}

std::string TimeSeries::header() const {
  std::string out;
  const std::size_t own = names_.size();
  for (std::size_t c = 0; c < own + appended_names_.size(); ++c) {
    if (c > 0) out += ',';
    out += c < own ? names_[c] : appended_names_[c - own];
    out += '[';
    out += c < own ? units_[c] : appended_units_.at(c - own);
    out += ']';
  }
  return out + '\n';
}

std::string partial_csv_path(const std::string& csv_path) {
  const std::string suffix = ".csv";
  const bool csv = csv_path.size() >= suffix.size() &&
                   csv_path.compare(csv_path.size() - suffix.size(), suffix.size(), suffix) == 0;
  return (csv ? csv_path.substr(0, csv_path.size() - suffix.size()) : csv_path) + ".partial.csv";
}

void TimeSeries::start_writer() {
  // The rows go to NAME.partial.csv as they are recorded, under the declared columns'
  // header: a run killed outright (SIGKILL) leaves what was written, in whole rows but
  // perhaps the last, under a name that says it is not the whole run.
  partial_path_ = partial_csv_path(csv_path_);
  scratch_fd_ = ::open(partial_path_.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (scratch_fd_ < 0) throw file_error(partial_path_, "cannot be created");
  header_bytes_ = declared_header().size();
  write_all(scratch_fd_, declared_header(), partial_path_);
  writer_ = std::make_unique<RowWriter>(names_.size(), [this](std::string_view text) {
    write_all(scratch_fd_, text, partial_path_);
  });
  batch_.reserve(std::max(kBatchBytes / sizeof(double), names_.size()));
}

void TimeSeries::commit_row() {
  for (std::size_t c = 0; c < row_.size(); ++c) {
    if (kept_index_[c] >= 0) kept_[static_cast<std::size_t>(kept_index_[c])].push_back(row_[c]);
  }
  ++rows_;
  if (csv_path_.empty() || row_.empty()) return;
  if (!writer_) start_writer();
  batch_.insert(batch_.end(), row_.begin(), row_.end());
  if (batch_.size() * sizeof(double) >= kBatchBytes) {
    const std::size_t capacity = batch_.capacity();
    writer_->push(std::move(batch_));
    batch_ = {};
    batch_.reserve(capacity);
  }
}

const std::vector<double>& TimeSeries::column(std::size_t channel) const {
  const int k = kept_index_.at(channel);
  if (k < 0) throw std::logic_error("channel '" + names_[channel] + "' is not kept in memory");
  const auto& values = kept_[static_cast<std::size_t>(k)];
  if (values.size() != rows_) throw std::logic_error("channel '" + names_[channel] + "' released");
  return values;
}

void TimeSeries::release(std::size_t channel) {
  const int k = kept_index_.at(channel);
  if (k >= 0) std::vector<double>().swap(kept_[static_cast<std::size_t>(k)]);
}

void TimeSeries::write_csv(const std::vector<std::vector<double>>& appended) {
  if (appended.size() != appended_names_.size()) {
    throw std::invalid_argument(std::to_string(appended.size()) + " columns appended where " +
                                std::to_string(appended_names_.size()) + " were announced");
  }
  for (std::size_t k = 0; k < appended.size(); ++k) {
    if (appended[k].size() != rows_)
      throw std::invalid_argument("channel '" + appended_names_[k] + "': wrong length");
  }
  if (!writer_) start_writer();  // no rows: the header alone
  if (!batch_.empty()) writer_->push(std::move(batch_));
  batch_ = {};
  writer_->finish();
  writer_.reset();
  if (appended_names_.empty()) {
    // The partial file is the whole CSV now: on disk, then named.
    if (::fsync(scratch_fd_) != 0) throw file_error(partial_path_, "cannot be written to disk");
    if (::rename(partial_path_.c_str(), csv_path_.c_str()) != 0)
      throw file_error(csv_path_, "cannot be named");
    return;
  }
  // The rows back from the partial file, each line with its appended cells.
  UnnamedFile file(csv_path_);
  std::string out = header();
  std::vector<char> chunk(kFlushBytes);
  std::string partial;  // a line cut by the chunk's end
  std::size_t row = 0;
  off_t offset = 0;
  const auto emit_line = [&](std::string_view line) {
    if (row >= rows_) throw std::runtime_error(csv_path_ + ": more rows read back than written");
    out.append(line);
    for (const std::vector<double>& column : appended) {
      out += ',';
      append_number(out, column[row]);
    }
    out += '\n';
    ++row;
  };
  offset = static_cast<off_t>(header_bytes_);  // past the declared columns' header
  while (true) {
    const ssize_t n = ::pread(scratch_fd_, chunk.data(), chunk.size(), offset);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw file_error(csv_path_, "cannot read back its rows");
    }
    if (n == 0) break;
    offset += n;
    std::string_view data(chunk.data(), static_cast<std::size_t>(n));
    while (!data.empty()) {
      const std::size_t end = data.find('\n');
      if (end == std::string_view::npos) {
        partial.append(data);
        break;
      }
      if (partial.empty()) {
        emit_line(data.substr(0, end));
      } else {
        partial.append(data.substr(0, end));
        emit_line(partial);
        partial.clear();
      }
      data.remove_prefix(end + 1);
    }
    if (out.size() >= kFlushBytes) {
      file.write(out);
      out.clear();
    }
  }
  if (row != rows_) {
    throw std::runtime_error(csv_path_ + ": read back " + std::to_string(row) + " rows of " +
                             std::to_string(rows_));
  }
  file.write(out);
  file.publish();
  ::unlink(partial_path_.c_str());
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string events_to_csv(const std::vector<Event>& events) {
  // The values' columns, in the order they first appear; one per name (with its first unit).
  std::vector<std::pair<std::string, std::string>> columns;
  for (const Event& e : events) {
    for (const EventValue& v : e.values) {
      const bool known = std::any_of(columns.begin(), columns.end(),
                                     [&](const auto& c) { return c.first == v.name; });
      if (!known) columns.emplace_back(v.name, v.unit);
    }
  }
  std::string out = "time[s],type,subject,detail";
  for (const auto& [name, unit] : columns) {
    out += ',';
    out += csv_cell(unit.empty() ? name : name + "[" + unit + "]");
  }
  out += "\n";
  for (const Event& e : events) {
    out += format_number(e.time) + "," + csv_cell(e.type) + "," + csv_cell(e.subject) + "," +
           csv_cell(e.detail);
    for (const auto& column : columns) {
      out += ",";
      for (const EventValue& v : e.values) {
        if (v.name == column.first) {
          out += format_number(v.value);
          break;
        }
      }
    }
    out += "\n";
  }
  return out;
}

}  // namespace gaitlab
