// SOILBIN_CHECK: guards internal invariants (a programming error, never bad input).
//
//   SOILBIN_CHECK(i < n) << "index " << i << " past " << n;
//   SOILBIN_CHECK_EQ(a.size(), b.size());
//
// A failed check prints file, line, the condition and the streamed message to stderr and aborts.
// Bad input is reported through Status (status.h), not through CHECK.
#ifndef SOILBIN_CORE_CHECK_H_
#define SOILBIN_CORE_CHECK_H_

#include <sstream>

namespace soilbin::internal {

class CheckFailure {
 public:
  CheckFailure(const char* file, int line, const char* condition);
  [[noreturn]] ~CheckFailure();
  std::ostream& stream() { return stream_; }

 private:
  std::ostringstream stream_;
};

// Lets `cond ? (void)0 : Voidify() & stream` compile with the stream's result discarded.
struct Voidify {
  void operator&(std::ostream&) {}
};

}  // namespace soilbin::internal

#define SOILBIN_CHECK(condition)                 \
  (condition) ? static_cast<void>(0)             \
              : ::soilbin::internal::Voidify() & \
                    ::soilbin::internal::CheckFailure(__FILE__, __LINE__, #condition).stream()

#define SOILBIN_CHECK_OP_(a, b, op) SOILBIN_CHECK((a)op(b)) << "(" << (a) << " vs " << (b) << ") "
#define SOILBIN_CHECK_EQ(a, b) SOILBIN_CHECK_OP_(a, b, ==)
#define SOILBIN_CHECK_NE(a, b) SOILBIN_CHECK_OP_(a, b, !=)
#define SOILBIN_CHECK_LT(a, b) SOILBIN_CHECK_OP_(a, b, <)
#define SOILBIN_CHECK_LE(a, b) SOILBIN_CHECK_OP_(a, b, <=)
#define SOILBIN_CHECK_GT(a, b) SOILBIN_CHECK_OP_(a, b, >)
#define SOILBIN_CHECK_GE(a, b) SOILBIN_CHECK_OP_(a, b, >=)

#endif  // SOILBIN_CORE_CHECK_H_
