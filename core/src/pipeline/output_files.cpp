#include "gaitlab/pipeline/output_files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "gaitlab/config/format.hpp"

namespace gaitlab {

void write_file_atomically(const std::string& path, const std::string& content) {
  const std::string temp = path + ".partial";
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(path + ": cannot be written: " + std::strerror(errno));
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(temp.c_str());
      throw std::runtime_error(path + ": write failed: " + why);
    }
    done += static_cast<std::size_t>(n);
  }
  // fsync before rename: otherwise a crash can leave the new name pointing at empty data.
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    ::unlink(temp.c_str());
    throw std::runtime_error(path + ": cannot be flushed: " + std::strerror(errno));
  }
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    ::unlink(temp.c_str());
    throw std::runtime_error(path + ": cannot be renamed into place: " + std::strerror(errno));
  }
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

namespace {
std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}
}  // namespace

std::string events_to_csv(const std::vector<Event>& events) {
  std::string out = "time[s],type,subject,detail\n";
  for (const Event& e : events) {
    out += format_number(e.time) + "," + csv_cell(e.type) + "," + csv_cell(e.subject) + "," +
           csv_cell(e.detail) + "\n";
  }
  return out;
}

}  // namespace gaitlab
