#include "app/app_options.hpp"

#include <cstdio>

namespace sm::app {

Result<AppOptions> parse_app_options(const std::vector<std::string>& args) {
  AppOptions o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> Result<std::string> {
      if (i + 1 >= args.size()) return Error(ErrorCode::invalid_argument, a + " needs a value");
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      o.help = true;
    } else if (a == "--self-test" || a == "--bench" || a == "--size" || a == "--bench-launch") {
      auto v = value();
      if (!v) return v.error();
      if (a == "--self-test") o.self_test = *v;
      else if (a == "--bench") o.bench_out = *v;
      else if (a == "--bench-launch") o.bench_launch_ns = std::atoll(v->c_str());
      else if (std::sscanf(v->c_str(), "%dx%d", &o.width, &o.height) != 2 || o.width < 200 || o.height < 200 ||
               o.width > 8192 || o.height > 8192)
        return Error(ErrorCode::invalid_argument, "--size wants WxH, each 200 … 8192, not \"" + *v + "\"");
    } else if (!a.empty() && a[0] == '-') {
      return Error(ErrorCode::invalid_argument, "unknown option " + a);
    } else if (o.document.empty()) {
      o.document = a;
    } else {
      return Error(ErrorCode::invalid_argument, "one document at a time, not also " + a);
    }
  }
  return o;
}

}  // namespace sm::app
