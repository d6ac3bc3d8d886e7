// Civil date-times for the sun models: validation, an ISO 8601 / RFC 3339 parser, formatting, the Julian
// day of NREL/TP-560-34302 eq. 4 and its inverse (Meeus, "Astronomical Algorithms", ch. 7), which carries
// seconds into days across month and year ends.
#include <cctype>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "krajina/core/sun.h"

namespace krajina {
namespace {

constexpr double kSecondsPerDay = 86400.0;

bool isLeapYear(int year, bool gregorian) {
  if (!gregorian) return year % 4 == 0;
  return (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
}

// Month lengths of the calendar julianDay() uses: Gregorian from 1582-10-15, Julian before. The ten days
// 1582-10-05..14 that never existed are not rejected; eq. 4 maps them onto the Gregorian days.
int daysInMonth(int year, int month) {
  static constexpr int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (month == 2) return isLeapYear(year, year > 1582) ? 29 : 28;
  return kDays[month - 1];
}

// Julian day number (the integer JD at noon) of a calendar date. Eq. 4 at 0h gives an integer + .5, exactly
// representable, so the sum below is exact.
std::int64_t dayNumber(int year, int month, int day) {
  DateTime midnight;
  midnight.year = year;
  midnight.month = month;
  midnight.day = day;
  return std::int64_t(std::llround(julianDay(midnight) + 0.5));
}

// Meeus ch. 7, "Calculation of the calendar date from the JD", for an integer day number (F = 0).
void civilFromDayNumber(std::int64_t z, int& year, int& month, int& day) {
  std::int64_t a = z;
  if (z >= 2299161) {
    const auto alpha = std::int64_t(std::floor((double(z) - 1867216.25) / 36524.25));
    a = z + 1 + alpha - std::int64_t(std::floor(double(alpha) / 4.0));
  }
  const std::int64_t b = a + 1524;
  const auto c = std::int64_t(std::floor((double(b) - 122.1) / 365.25));
  const auto d = std::int64_t(std::floor(365.25 * double(c)));
  const auto e = std::int64_t(std::floor(double(b - d) / 30.6001));
  day = int(b - d - std::int64_t(std::floor(30.6001 * double(e))));
  month = int(e < 14 ? e - 1 : e - 13);
  year = int(month > 2 ? c - 4716 : c - 4715);
}

// A cursor over the text being parsed; errors name the text and the 1-based column.
class Cursor {
 public:
  explicit Cursor(std::string_view text) : text_(text) {}

  bool atEnd() const { return pos_ >= text_.size(); }
  char peek() const { return atEnd() ? '\0' : text_[pos_]; }
  std::size_t column() const { return pos_ + 1; }
  void advance() { ++pos_; }

  Error error(std::size_t column, std::string_view what) const {
    return Error{fmt::format("date-time \"{}\": column {}: {}", text_, column, what)};
  }
  Error error(std::string_view what) const { return error(column(), what); }

  std::string describeHere() const {
    if (atEnd()) return "the end of the text";
    const char c = text_[pos_];
    if (std::isprint(static_cast<unsigned char>(c))) return fmt::format("'{}'", c);
    return fmt::format("byte 0x{:02x}", static_cast<unsigned char>(c));
  }

  // Exactly `count` decimal digits.
  Result<int> digits(int count, std::string_view field) {
    int value = 0;
    for (int i = 0; i < count; ++i) {
      if (atEnd() || !std::isdigit(static_cast<unsigned char>(peek()))) {
        return error(fmt::format("expected {} digits for the {}, found {}", count, field, describeHere()));
      }
      value = value * 10 + (peek() - '0');
      advance();
    }
    return value;
  }

  Status expect(char c, std::string_view after) {
    if (peek() != c)
      return error(fmt::format("expected '{}' after the {}, found {}", c, after, describeHere()));
    advance();
    return Ok{};
  }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
};

Status checkRange(const Cursor& cursor, std::size_t column, std::string_view field, int value, int lo,
                  int hi) {
  if (value < lo || value > hi)
    return cursor.error(column, fmt::format("{} {} outside {}..{}", field, value, lo, hi));
  return Ok{};
}

}  // namespace

Status validateDateTime(const DateTime& t) {
  auto bad = [](std::string_view field, auto value, std::string_view range) {
    return Error{fmt::format("date-time: {} {} outside {}", field, value, range)};
  };
  if (t.month < 1 || t.month > 12) return bad("month", t.month, "1..12");
  const int days = daysInMonth(t.year, t.month);
  if (t.day < 1 || t.day > days)
    return bad("day", t.day, fmt::format("1..{} for {:04}-{:02}", days, t.year, t.month));
  if (t.hour < 0 || t.hour > 23) return bad("hour", t.hour, "0..23");
  if (t.minute < 0 || t.minute > 59) return bad("minute", t.minute, "0..59");
  if (!(t.second >= 0.0 && t.second < 60.0)) return bad("second", t.second, "[0, 60)");
  if (!(std::abs(t.utc_offset_h) <= 18.0)) return bad("UTC offset", t.utc_offset_h, "-18..18 h");
  return Ok{};
}

Result<DateTime> parseDateTime(std::string_view text, std::optional<double> zone_if_missing_h) {
  Cursor in(text);
  DateTime t;

  // Date: [±]YYYY-MM-DD.
  int year_sign = 1;
  if (in.peek() == '-' || in.peek() == '+') {
    year_sign = in.peek() == '-' ? -1 : 1;
    in.advance();
  }
  auto year = in.digits(4, "year");
  if (!year) return year.error();
  t.year = year_sign * *year;
  if (auto s = in.expect('-', "year"); !s) return s.error();
  const std::size_t month_column = in.column();
  auto month = in.digits(2, "month");
  if (!month) return month.error();
  if (auto s = checkRange(in, month_column, "month", *month, 1, 12); !s) return s.error();
  t.month = *month;
  if (auto s = in.expect('-', "month"); !s) return s.error();
  const std::size_t day_column = in.column();
  auto day = in.digits(2, "day");
  if (!day) return day.error();
  if (const int days = daysInMonth(t.year, t.month); *day < 1 || *day > days) {
    return in.error(day_column,
                    fmt::format("day {} outside 1..{} for {:04}-{:02}", *day, days, t.year, t.month));
  }
  t.day = *day;

  // Time: (T|t|space)hh:mm[:ss[.fff]].
  if (!in.atEnd() && (in.peek() == 'T' || in.peek() == 't' || in.peek() == ' ')) {
    in.advance();
    const std::size_t hour_column = in.column();
    auto hour = in.digits(2, "hour");
    if (!hour) return hour.error();
    if (auto s = checkRange(in, hour_column, "hour", *hour, 0, 23); !s) return s.error();
    t.hour = *hour;
    if (auto s = in.expect(':', "hour"); !s) return s.error();
    const std::size_t minute_column = in.column();
    auto minute = in.digits(2, "minute");
    if (!minute) return minute.error();
    if (auto s = checkRange(in, minute_column, "minute", *minute, 0, 59); !s) return s.error();
    t.minute = *minute;
    if (in.peek() == ':') {
      in.advance();
      const std::size_t second_column = in.column();
      auto second = in.digits(2, "second");
      if (!second) return second.error();
      if (auto s = checkRange(in, second_column, "second", *second, 0, 59); !s) return s.error();
      t.second = *second;
      if (in.peek() == '.' || in.peek() == ',') {
        in.advance();
        if (!std::isdigit(static_cast<unsigned char>(in.peek()))) {
          return in.error(fmt::format("expected digits after the decimal mark, found {}", in.describeHere()));
        }
        double scale = 0.1;
        while (std::isdigit(static_cast<unsigned char>(in.peek()))) {
          t.second += scale * (in.peek() - '0');
          scale *= 0.1;
          in.advance();
        }
      }
    }
  }

  // Offset: Z | ±hh[[:]mm] | nothing.
  if (in.atEnd()) {
    if (!zone_if_missing_h) {
      return in.error("no UTC offset (\"Z\" or \"±hh:mm\") and no time zone given for this date-time");
    }
    t.utc_offset_h = *zone_if_missing_h;
  } else if (in.peek() == 'Z' || in.peek() == 'z') {
    in.advance();
    t.utc_offset_h = 0.0;
  } else if (in.peek() == '+' || in.peek() == '-') {
    const double sign = in.peek() == '-' ? -1.0 : 1.0;
    in.advance();
    const std::size_t hours_column = in.column();
    auto hours = in.digits(2, "offset hours");
    if (!hours) return hours.error();
    if (auto s = checkRange(in, hours_column, "offset hours", *hours, 0, 18); !s) return s.error();
    int minutes = 0;
    if (in.peek() == ':') in.advance();
    if (std::isdigit(static_cast<unsigned char>(in.peek()))) {
      const std::size_t minutes_column = in.column();
      auto m = in.digits(2, "offset minutes");
      if (!m) return m.error();
      if (auto s = checkRange(in, minutes_column, "offset minutes", *m, 0, 59); !s) return s.error();
      minutes = *m;
    }
    t.utc_offset_h = sign * (*hours + minutes / 60.0);
  } else {
    return in.error(fmt::format("expected 'T', a UTC offset or the end, found {}", in.describeHere()));
  }
  if (!in.atEnd()) return in.error(fmt::format("unexpected {} after the date-time", in.describeHere()));

  if (!(std::abs(t.utc_offset_h) <= 18.0))
    return in.error(fmt::format("UTC offset {} h outside -18..18", t.utc_offset_h));
  return t;
}

std::string formatDateTime(const DateTime& t) {
  std::string out = t.year < 0 ? fmt::format("{:05}", t.year) : fmt::format("{:04}", t.year);
  long long ms = std::llround(t.second * 1000.0);
  if (ms > 59999) ms = 59999;  // 59.9996 s must not print as 60
  out += fmt::format("-{:02}-{:02}T{:02}:{:02}:{:02}", t.month, t.day, t.hour, t.minute, ms / 1000);
  if (ms % 1000 != 0) out += fmt::format(".{:03}", ms % 1000);
  const long long offset_min = std::llround(t.utc_offset_h * 60.0);
  if (offset_min == 0) {
    out += 'Z';
  } else {
    const long long a = offset_min < 0 ? -offset_min : offset_min;
    out += fmt::format("{}{:02}:{:02}", offset_min < 0 ? '-' : '+', a / 60, a % 60);
  }
  return out;
}

// NREL/TP-560-34302 eq. 4 (Meeus ch. 7): INT is truncation toward zero, as in the report.
double julianDay(const DateTime& t, double delta_ut1_s) {
  int y = t.year;
  int m = t.month;
  const double day =
      t.day + (t.hour - t.utc_offset_h + (t.minute + (t.second + delta_ut1_s) / 60.0) / 60.0) / 24.0;
  if (m < 3) {
    y -= 1;
    m += 12;
  }
  double jd = std::trunc(365.25 * (y + 4716.0)) + std::trunc(30.6001 * (m + 1)) + day - 1524.5;
  if (jd > 2299160.0) {  // Gregorian calendar
    const double a = std::trunc(y / 100.0);
    jd += 2.0 - a + std::trunc(a / 4.0);
  }
  return jd;
}

DateTime addSeconds(const DateTime& t, double seconds) {
  double second_of_day = t.hour * 3600.0 + t.minute * 60.0 + t.second + seconds;
  auto carry_days = std::int64_t(std::floor(second_of_day / kSecondsPerDay));
  second_of_day -= double(carry_days) * kSecondsPerDay;
  if (second_of_day >= kSecondsPerDay) {  // rounding just below a day boundary
    second_of_day -= kSecondsPerDay;
    ++carry_days;
  }
  if (second_of_day < 0.0) second_of_day = 0.0;

  DateTime out = t;
  civilFromDayNumber(dayNumber(t.year, t.month, t.day) + carry_days, out.year, out.month, out.day);
  out.hour = int(second_of_day / 3600.0);
  out.minute = int((second_of_day - out.hour * 3600.0) / 60.0);
  out.second = second_of_day - out.hour * 3600.0 - out.minute * 60.0;
  if (out.second < 0.0) out.second = 0.0;
  return out;
}

}  // namespace krajina
