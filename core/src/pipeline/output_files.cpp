#include "gaitlab/pipeline/output_files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <stdexcept>

#include "gaitlab/config/diagnostics.hpp"
#include "gaitlab/config/format.hpp"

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
}  // namespace

UnnamedFile::UnnamedFile(std::string path) : path_(std::move(path)) {
  fs::path folder = fs::path(path_).parent_path();
  if (folder.empty()) folder = ".";
  fd_ = ::open(folder.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0644);
  if (fd_ < 0 && (errno == EOPNOTSUPP || errno == EISDIR || errno == EINVAL)) {
    fallback_ = (folder / hidden_name(path_, ".partial")).string();
    fd_ = ::open(fallback_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  }
  if (fd_ < 0) throw file_error(path_, "cannot be written");
}

UnnamedFile::~UnnamedFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!fallback_.empty()) ::unlink(fallback_.c_str());
}

void UnnamedFile::write(std::string_view content) {
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd_, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw file_error(path_, "write failed");
    }
    done += static_cast<std::size_t>(n);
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

int TimeSeries::declare(const std::string& name, const std::string& unit) {
  if (!data_.empty()) throw std::logic_error("channel '" + name + "' declared after the first row");
  for (const std::string& n : names_) {
    if (n == name) throw std::invalid_argument("channel '" + name + "' is declared twice");
  }
  names_.push_back(name);
  units_.push_back(unit);
  row_.push_back(0.0);
  return static_cast<int>(names_.size() - 1);
}

void TimeSeries::commit_row() {
  data_.insert(data_.end(), row_.begin(), row_.end());
}

std::vector<double> TimeSeries::column(std::size_t channel) const {
  const std::size_t n = names_.size();
  std::vector<double> out;
  out.reserve(rows());
  for (std::size_t r = 0; r < rows(); ++r) out.push_back(data_[r * n + channel]);
  return out;
}

void TimeSeries::append_columns(const std::vector<std::string>& names,
                                const std::vector<std::string>& units,
                                const std::vector<std::vector<double>>& columns) {
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (columns.at(k).size() != rows())
      throw std::invalid_argument("channel '" + names[k] + "': wrong length");
    if (std::find(names_.begin(), names_.end(), names[k]) != names_.end() ||
        std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(k), names[k]) !=
            names.begin() + static_cast<std::ptrdiff_t>(k)) {
      throw std::invalid_argument("channel '" + names[k] + "' is declared twice");
    }
  }
  // The rows are interleaved: rebuild them once for all the new columns.
  const std::size_t n = names_.size();
  std::vector<double> data;
  data.reserve(data_.size() + rows() * names.size());
  for (std::size_t r = 0; r < rows(); ++r) {
    data.insert(data.end(), data_.begin() + static_cast<std::ptrdiff_t>(r * n),
                data_.begin() + static_cast<std::ptrdiff_t>((r + 1) * n));
    for (const std::vector<double>& column : columns) data.push_back(column[r]);
  }
  data_ = std::move(data);
  names_.insert(names_.end(), names.begin(), names.end());
  units_.insert(units_.end(), units.begin(), units.end());
  row_.resize(names_.size(), 0.0);
}

std::string TimeSeries::to_csv() const {
  std::string out;
  for (std::size_t c = 0; c < names_.size(); ++c) {
    if (c > 0) out += ',';
    out += names_[c] + "[" + units_[c] + "]";
  }
  out += '\n';
  const std::size_t n = names_.size();
  for (std::size_t r = 0; n > 0 && r < data_.size() / n; ++r) {
    for (std::size_t c = 0; c < n; ++c) {
      if (c > 0) out += ',';
      out += format_number(data_[r * n + c]);
    }
    out += '\n';
  }
  return out;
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
  std::string out = "time[s],type,subject,detail\n";
  for (const Event& e : events) {
    out += format_number(e.time) + "," + csv_cell(e.type) + "," + csv_cell(e.subject) + "," +
           csv_cell(e.detail) + "\n";
  }
  return out;
}

}  // namespace gaitlab
