// Status: the result of an operation that can fail through the user's fault
// (a bad file, a bad configuration key, a malformed stream). The message names
// what was wrong and where: file, line, offset, key.
#ifndef VPSIM_CORE_STATUS_H_
#define VPSIM_CORE_STATUS_H_

#include <string>
#include <utility>

namespace vpsim {

class Status {
 public:
  Status() = default;  // ok
  static Status Ok() { return Status(); }
  static Status Error(std::string message) { return Status(std::move(message)); }

  bool ok() const { return !failed_; }
  const std::string& message() const { return message_; }

 private:
  explicit Status(std::string message)
      : failed_(true), message_(std::move(message)) {}
  bool failed_ = false;
  std::string message_;
};

}  // namespace vpsim

#endif  // VPSIM_CORE_STATUS_H_
