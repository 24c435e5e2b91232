// What the pages' files refer to (data/web, three.js in vendor/three included): nothing on another
// server, and every page, script and stylesheet they load is one the server serves, at the URL
// they load it from; the login page loads only what is served without a session. Read from the
// files' text: module specifiers and HTML src/href in code (comments skipped: three.js' own
// comments show usage examples), and any string literal naming another server.
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mocap/web/web_assets.h"
#include "mocap/web/web_server.h"
#include "takes_fixture.h"

namespace mocap::web::test {
namespace {

namespace fs = std::filesystem;

struct Reference {
  std::string target;  // as written: "./app.js", "/style.css"
  bool loads;          // fetched to show the page (a script, a stylesheet); not a link
  int line;
};

bool is_comment(const std::string& line) {
  const auto start = line.find_first_not_of(" \t");
  if (start == std::string::npos) return true;
  const std::string_view s = std::string_view(line).substr(start);
  return s.starts_with("*") || s.starts_with("//") || s.starts_with("/*") || s.starts_with("<!--");
}

bool mentions(const std::string& line, std::initializer_list<const char*> words) {
  for (const char* w : words)
    if (line.find(w) != std::string::npos) return true;
  return false;
}

// The code lines of a file, with their numbers.
std::vector<std::pair<int, std::string>> code_lines(const std::string& text) {
  std::vector<std::pair<int, std::string>> lines;
  std::size_t begin = 0;
  for (int n = 1; begin < text.size(); ++n) {
    auto end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(begin, end - begin);
    if (!is_comment(line)) lines.emplace_back(n, std::move(line));
    begin = end + 1;
  }
  return lines;
}

std::vector<Reference> references(const std::string& text, bool html) {
  static const std::regex module_from(R"(\bfrom\s*['"]([^'"]+)['"])");
  static const std::regex module_dynamic(R"(\bimport\s*\(\s*['"]([^'"]+)['"])");
  static const std::regex module_bare(R"(^\s*import\s*['"]([^'"]+)['"])");
  static const std::regex html_load(R"(\b(src|href)\s*=\s*"([^"#]*))", std::regex::icase);
  std::vector<Reference> refs;
  for (const auto& [n, line] : code_lines(text)) {
    if (html) {
      if (!mentions(line, {"src", "href", "SRC", "HREF"})) continue;
      for (std::sregex_iterator m(line.begin(), line.end(), html_load), end; m != end; ++m) {
        // An <a href> navigates; a <link href> or a src loads.
        const auto tag = line.rfind('<', static_cast<std::size_t>(m->position()));
        const bool anchor = tag != std::string::npos && line.compare(tag, 3, "<a ") == 0;
        refs.push_back({(*m)[2].str(), !anchor, n});
      }
      continue;
    }
    if (!mentions(line, {"from", "import"})) continue;
    for (const auto* re : {&module_from, &module_dynamic, &module_bare})
      for (std::sregex_iterator m(line.begin(), line.end(), *re), end; m != end; ++m)
        refs.push_back({(*m)[1].str(), true, n});
  }
  return refs;
}

// "/vendor/three/BVHLoader.js" + "./three.module.js" -> "/vendor/three/three.module.js"; "" when
// the target is not a path on this server (another server, or a bare module name).
std::string resolve(const std::string& from_url, const std::string& target) {
  if (target.starts_with("//") || target.find(':') != std::string::npos) return "";
  if (target.starts_with("/")) return target;
  std::string dir = from_url.substr(0, from_url.rfind('/') + 1);
  std::string rest = target;
  if (!rest.starts_with("./") && !rest.starts_with("../")) return "";
  while (true) {
    if (rest.starts_with("./")) {
      rest = rest.substr(2);
    } else if (rest.starts_with("../") && dir.size() > 1) {
      rest = rest.substr(3);
      dir = dir.substr(0, dir.rfind('/', dir.size() - 2) + 1);
    } else {
      break;
    }
  }
  return dir + rest;
}

// The URL a file of the assets folder is served at, or "" when it is not served.
std::string url_of(const fs::path& relative) {
  const std::string url = relative == "index.html" ? "/" : "/" + relative.generic_string();
  const WebAsset* a = web_asset(url);
  return a && relative.generic_string() == a->file ? url : "";
}

struct PageFile {
  fs::path relative;
  std::string text;
};

std::vector<PageFile> page_files() {
  std::vector<PageFile> files;
  const fs::path root = default_assets_dir();
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    const auto ext = entry.path().extension();
    if (entry.is_regular_file() && (ext == ".html" || ext == ".js" || ext == ".css"))
      files.push_back({fs::relative(entry.path(), root), TakesFixture::read(entry.path())});
  }
  return files;
}

TEST(WebPageReferences, EveryFileLoadedIsServedAtTheURLItIsLoadedFrom) {
  int loads = 0;
  for (const auto& f : page_files()) {
    const std::string from = url_of(f.relative);
    if (from.empty()) continue;  // not served: nothing loads what it names
    const bool is_public = !web_asset(from)->needs_session;
    for (const auto& ref : references(f.text, f.relative.extension() == ".html")) {
      const std::string where = f.relative.string() + ":" + std::to_string(ref.line);
      const std::string url = resolve(from, ref.target);
      ASSERT_FALSE(url.empty()) << where << ": '" << ref.target << "' is no path on this server";
      const WebAsset* target = web_asset(url);
      ASSERT_NE(target, nullptr) << where << ": " << url << " is not served (web_assets.cc)";
      EXPECT_TRUE(fs::is_regular_file(fs::path(default_assets_dir()) / target->file)) << url;
      if (ref.loads && is_public) {
        EXPECT_FALSE(target->needs_session)
            << where << ": the login page loads " << url << ", which needs a session";
      }
      loads += ref.loads;
    }
  }
  // The three pages' stylesheet and script, the modules, three.js' own imports.
  EXPECT_GE(loads, 20);
}

TEST(WebPageReferences, NothingNamesAnotherServer) {
  // A string literal with a scheme or a network path, in code; XML namespace names are
  // identifiers that are never fetched (three.js creates elements with them).
  static constexpr std::string_view kXmlNamespaces = "http://www.w3.org/";
  static const std::regex remote(R"(['"`](https?:|wss?:|ftp:)?//[A-Za-z0-9])");
  static const std::regex html_remote(R"(\b(src|href|action)\s*=\s*["']?\s*([a-z]+:|//))",
                                      std::regex::icase);
  static const std::regex css_remote(R"((url\(|@import)\s*['"]?\s*([a-z]+:|//))",
                                     std::regex::icase);
  int files = 0;
  for (const auto& f : page_files()) {
    const auto ext = f.relative.extension();
    for (const auto& [n, line] : code_lines(f.text)) {
      if (!mentions(line, {"//", ":"})) continue;
      const std::string where = f.relative.string() + ":" + std::to_string(n);
      std::smatch m;
      if (std::regex_search(line, m, remote) &&
          !line.substr(static_cast<std::size_t>(m.position()) + 1).starts_with(kXmlNamespaces))
        ADD_FAILURE() << where << ": " << line.substr(0, 200);
      if (ext == ".html" && std::regex_search(line, html_remote))
        ADD_FAILURE() << where << ": " << line.substr(0, 200);
      if (ext == ".css" && std::regex_search(line, css_remote))
        ADD_FAILURE() << where << ": " << line.substr(0, 200);
    }
    ++files;
  }
  EXPECT_GE(files, 14);
}

TEST(WebPageReferences, TheCheckSeesWhatItLooksFor) {
  // The readers above on lines that must and must not count.
  const auto js = references(
      "import { a } from './a.js';\n * import { b } from 'three';\n"
      "} from '/vendor/x.js';\nconst m = await import('./m.js');\n",
      false);
  ASSERT_EQ(js.size(), 3U);
  EXPECT_EQ(js[0].target, "./a.js");
  EXPECT_EQ(js[1].target, "/vendor/x.js");
  EXPECT_EQ(js[2].target, "./m.js");
  const auto html = references(
      "<link rel=\"stylesheet\" href=\"/s.css\">\n"
      "<a href=\"/\">x</a> <script src=\"/t.js\"></script>\n",
      true);
  ASSERT_EQ(html.size(), 3U);
  EXPECT_TRUE(html[0].loads);
  EXPECT_FALSE(html[1].loads);
  EXPECT_TRUE(html[2].loads);
  EXPECT_EQ(resolve("/vendor/three/BVHLoader.js", "./three.module.js"),
            "/vendor/three/three.module.js");
  EXPECT_EQ(resolve("/vendor/three/x.js", "../../app.js"), "/app.js");
  EXPECT_EQ(resolve("/take.js", "three"), "");
  EXPECT_EQ(resolve("/take.js", "https://cdn.example/three.js"), "");
  EXPECT_EQ(resolve("/take.js", "//cdn.example/three.js"), "");
}

}  // namespace
}  // namespace mocap::web::test
