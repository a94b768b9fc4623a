// The lab's classes over bulk files (spec/09, 'Bulk files'): the batch driver.
//
//   batch EXPORT_DIR ANSWERS_DIR
//
// Reads the export's manifest.json and its input columns (.npy files, numpy's
// format 1.0-3.0, each header parsed as the format defines it), runs
// Sphere::getIntersections or Plane::intersection over every row, exactly as
// driver.cc does over case lines, and writes ANSWERS_DIR: one .npy file per
// answer column the export's manifest lists under "answers" (kind, count,
// value0, ...), and a manifest.json naming the cases it answers.  The classes
// compute in float, so the export must be a binary32 one; its inputs are then
// binary32 numbers, each read exactly.  Inputs the classes refuse (they throw
// std::invalid_argument) are answered as kind 'error'.  ANSWERS_DIR is written
// into a temporary directory beside it and renamed into place.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "plane.h"
#include "ray.h"
#include "sphere.h"

namespace fs = std::filesystem;

namespace {

struct Failure {
    std::string what;
};

// ---- JSON, as much as a manifest needs: objects, arrays, strings, numbers, literals ----

struct Json {
    enum Kind { Null, Bool, Number, String, Array, Object } kind = Null;
    std::string text;     // a string's value, or a number's text as written (kept exact)
    bool flag = false;
    std::vector<Json> items;
    std::vector<std::pair<std::string, Json>> fields;

    const Json *find(const std::string &key) const {
        for (const auto &f : fields)
            if (f.first == key) return &f.second;
        return nullptr;
    }
    const Json &at(const std::string &key, Kind want, const std::string &where) const {
        const Json *j = find(key);
        if (!j || j->kind != want) throw Failure{where + ": no field '" + key + "' of the right type"};
        return *j;
    }
};

class JsonReader {
    const std::string &s;
    size_t i = 0;
    std::string where;

    [[noreturn]] void fail(const std::string &what) {
        throw Failure{where + ": " + what + " at byte " + std::to_string(i)};
    }
    void space() {
        while (i < s.size() && std::strchr(" \t\r\n", s[i])) ++i;
    }
    void expect(char c) {
        space();
        if (i >= s.size() || s[i] != c) fail(std::string("expected '") + c + "'");
        ++i;
    }
    std::string string() {
        expect('"');
        std::string out;
        while (i < s.size() && s[i] != '"') {
            char c = s[i++];
            if (c != '\\') {
                out += c;
                continue;
            }
            if (i >= s.size()) fail("a string ends inside an escape");
            char e = s[i++];
            const char *plain = "\"\\/bfnrt", *meant = "\"\\/\b\f\n\r\t";
            if (const char *p = std::strchr(plain, e); p && e) {
                out += meant[p - plain];
            } else if (e == 'u' && i + 4 <= s.size()) {
                unsigned code = std::stoul(s.substr(i, 4), nullptr, 16);
                i += 4;
                if (code < 0x80) {   // the manifests are ASCII; others kept as UTF-8
                    out += static_cast<char>(code);
                } else if (code < 0x800) {
                    out += static_cast<char>(0xC0 | (code >> 6));
                    out += static_cast<char>(0x80 | (code & 0x3F));
                } else {
                    out += static_cast<char>(0xE0 | (code >> 12));
                    out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
                    out += static_cast<char>(0x80 | (code & 0x3F));
                }
            } else {
                fail("a bad escape");
            }
        }
        if (i >= s.size()) fail("a string does not end");
        ++i;
        return out;
    }

public:
    JsonReader(const std::string &text, std::string where) : s(text), where(std::move(where)) {}

    Json value() {
        space();
        if (i >= s.size()) fail("the text ends early");
        Json j;
        char c = s[i];
        if (c == '{') {
            j.kind = Json::Object;
            ++i;
            space();
            if (i < s.size() && s[i] == '}') return ++i, j;
            for (;;) {
                std::string key = string();
                expect(':');
                j.fields.emplace_back(key, value());
                space();
                if (i < s.size() && s[i] == ',') { ++i; continue; }
                expect('}');
                return j;
            }
        }
        if (c == '[') {
            j.kind = Json::Array;
            ++i;
            space();
            if (i < s.size() && s[i] == ']') return ++i, j;
            for (;;) {
                j.items.push_back(value());
                space();
                if (i < s.size() && s[i] == ',') { ++i; continue; }
                expect(']');
                return j;
            }
        }
        if (c == '"') {
            j.kind = Json::String;
            j.text = string();
            return j;
        }
        for (const char *word : {"true", "false", "null"})
            if (s.compare(i, std::strlen(word), word) == 0) {
                i += std::strlen(word);
                j.kind = word[0] == 'n' ? Json::Null : Json::Bool;
                j.flag = word[0] == 't';
                return j;
            }
        size_t start = i;
        while (i < s.size() && std::strchr("+-0123456789.eE", s[i])) ++i;
        if (i == start) fail("not a JSON value");
        j.kind = Json::Number;
        j.text = s.substr(start, i - start);
        return j;
    }
    void end() {
        space();
        if (i != s.size()) fail("text after the JSON value");
    }
};

Json readJson(const fs::path &path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Failure{path.string() + " cannot be read"};
    std::stringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    JsonReader reader(s, path.string());
    Json j = reader.value();
    reader.end();
    return j;
}

std::string quoted(const std::string &s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
            char buffer[8];
            std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
            out += buffer;
        } else {
            out += c;
        }
    }
    return out + "\"";
}

// ---- .npy files (numpy.lib.format): a 1-D '<f8' or '<i8' array ----

// The header's dict literal: {'descr': '<f8', 'fortran_order': False, 'shape': (N,), }
// read token by token (quoted strings, True/False, a tuple of integers), its keys exactly these three.
struct NpyHeader {
    std::string descr;
    bool fortran = false;
    std::vector<long long> shape;
};

NpyHeader parseNpyDict(const std::string &h, const std::string &name) {
    size_t i = 0;
    auto fail = [&](const std::string &what) -> Failure {
        return Failure{name + ": the .npy header " + what};
    };
    auto space = [&] { while (i < h.size() && std::strchr(" \t\n", h[i])) ++i; };
    auto literal = [&]() -> std::string {
        space();
        if (i >= h.size() || (h[i] != '\'' && h[i] != '"')) throw fail("has a key or descr that is not a string");
        char q = h[i++];
        size_t end = h.find(q, i);
        if (end == std::string::npos) throw fail("has a string that does not end");
        std::string out = h.substr(i, end - i);
        i = end + 1;
        return out;
    };
    auto punct = [&](char c) {
        space();
        if (i >= h.size() || h[i] != c) throw fail(std::string("lacks '") + c + "'");
        ++i;
    };
    NpyHeader out;
    std::map<std::string, bool> seen;
    punct('{');
    for (;;) {
        space();
        if (i < h.size() && h[i] == '}') break;
        std::string key = literal();
        punct(':');
        space();
        if (key == "descr") {
            out.descr = literal();
        } else if (key == "fortran_order") {
            if (h.compare(i, 4, "True") == 0) out.fortran = true, i += 4;
            else if (h.compare(i, 5, "False") == 0) out.fortran = false, i += 5;
            else throw fail("has a fortran_order that is not True or False");
        } else if (key == "shape") {
            punct('(');
            for (;;) {
                space();
                if (i < h.size() && h[i] == ')') break;
                size_t start = i;
                while (i < h.size() && h[i] >= '0' && h[i] <= '9') ++i;
                if (i == start) throw fail("has a shape that is not a tuple of integers");
                out.shape.push_back(std::stoll(h.substr(start, i - start)));
                space();
                if (i < h.size() && h[i] == ',') ++i;
            }
            ++i;
        } else {
            throw fail("has the key '" + key + "'");
        }
        if (seen[key]) throw fail("repeats '" + key + "'");
        seen[key] = true;
        space();
        if (i < h.size() && h[i] == ',') ++i;
    }
    if (seen.size() != 3) throw fail("lacks one of descr, fortran_order, shape");
    ++i;   // past the '}': only the padding may follow
    if (h.find_first_not_of(" \n", i) != std::string::npos) throw fail("has text after the dict");
    return out;
}

static_assert(sizeof(double) == 8 && sizeof(long long) == 8, "binary64 and int64");

bool littleEndian() {
    const uint16_t one = 1;
    unsigned char first;
    std::memcpy(&first, &one, 1);
    return first == 1;
}

// The values of a 1-D .npy file of `descr`, `length` long, as 8-byte words.
std::vector<uint64_t> readNpy(const fs::path &path, const std::string &descr, long long length) {
    const std::string name = path.string();
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Failure{name + " is missing or cannot be read"};
    char start[8];
    if (!in.read(start, 8) || std::memcmp(start, "\x93NUMPY", 6) != 0)
        throw Failure{name + " is not a .npy file (no \\x93NUMPY magic string)"};
    int major = static_cast<unsigned char>(start[6]);
    if (major < 1 || major > 3 || start[7] != 0)
        throw Failure{name + ": .npy version " + std::to_string(major) + ", not 1.0, 2.0 or 3.0"};
    unsigned char size[4] = {0, 0, 0, 0};
    if (!in.read(reinterpret_cast<char *>(size), major == 1 ? 2 : 4))
        throw Failure{name + ": the .npy header is cut short"};
    size_t headerLength = size[0] | size[1] << 8 | size[2] << 16 | static_cast<size_t>(size[3]) << 24;
    std::string header(headerLength, '\0');
    if (!in.read(&header[0], static_cast<std::streamsize>(headerLength)))
        throw Failure{name + ": the .npy header is cut short"};
    NpyHeader h = parseNpyDict(header, name);
    if (h.descr != descr) throw Failure{name + " holds '" + h.descr + "' values, not '" + descr + "'"};
    if (h.shape.size() != 1) throw Failure{name + " is not a 1-D array"};
    if (h.shape[0] != length)
        throw Failure{name + " holds " + std::to_string(h.shape[0]) + " values, not " + std::to_string(length)};
    std::vector<uint64_t> words(static_cast<size_t>(length));
    in.read(reinterpret_cast<char *>(words.data()), static_cast<std::streamsize>(8 * words.size()));
    if (static_cast<size_t>(in.gcount()) != 8 * words.size() || in.peek() != EOF)
        throw Failure{name + ": the data is not " + std::to_string(length) + " values long"};
    if (!littleEndian())
        for (auto &w : words) w = __builtin_bswap64(w);
    return words;
}

std::string npyHeader(const std::string &descr, size_t length) {
    std::string dict = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': (" +
                       std::to_string(length) + ",), }";
    size_t total = 10 + dict.size() + 1;
    dict += std::string((64 - total % 64) % 64, ' ') + "\n";
    std::string out = std::string("\x93NUMPY\x01\x00", 8);
    out += static_cast<char>(dict.size() & 0xFF);
    out += static_cast<char>(dict.size() >> 8);
    return out + dict;
}

void writeNpy(const fs::path &path, const std::string &descr, std::vector<uint64_t> words) {
    if (!littleEndian())
        for (auto &w : words) w = __builtin_bswap64(w);
    std::ofstream out(path, std::ios::binary);
    std::string header = npyHeader(descr, words.size());
    out.write(header.data(), static_cast<std::streamsize>(header.size()));
    out.write(reinterpret_cast<const char *>(words.data()), static_cast<std::streamsize>(8 * words.size()));
    if (!out.flush()) throw Failure{path.string() + " cannot be written"};
}

double asDouble(uint64_t w) {
    double d;
    std::memcpy(&d, &w, 8);
    return d;
}

uint64_t wordOf(double d) {
    uint64_t w;
    std::memcpy(&w, &d, 8);
    return w;
}

// ---- the cases ----

class Inputs {
    std::map<std::string, std::vector<uint64_t>> columns;
    std::map<std::string, std::string> descrs;

public:
    Inputs(const fs::path &dir, const Json &manifest, long long count) {
        for (const Json &c : manifest.at("columns", Json::Array, "manifest.json").items) {
            if (c.at("role", Json::String, "a column").text != "input") continue;
            const std::string &name = c.at("name", Json::String, "a column").text;
            const std::string &descr = c.at("dtype", Json::String, name).text;
            columns[name] = readNpy(dir / c.at("file", Json::String, name).text, descr, count);
            descrs[name] = descr;
        }
    }
    const std::vector<uint64_t> &column(const std::string &name, const std::string &descr) const {
        auto found = columns.find(name);
        if (found == columns.end()) throw Failure{"the export has no input column '" + name + "'"};
        if (descrs.at(name) != descr) throw Failure{"input column " + name + " is not '" + descr + "'"};
        return found->second;
    }
};

// A binary32 export's number column read as floats: every value must be a float exactly.
std::vector<float> floats(const Inputs &in, const std::string &name) {
    std::vector<float> out;
    for (uint64_t w : in.column(name, "<f8")) {
        double d = asDouble(w);
        float f = static_cast<float>(d);
        if (static_cast<double>(f) != d && d == d)
            throw Failure{"input column " + name + " holds " + std::to_string(d) +
                          ", not a binary32 number: export with --precision binary32"};
        out.push_back(f);
    }
    return out;
}

struct Answers {
    std::vector<uint64_t> kind, count, value0, value1;
};

const long long HITS = 0, ERROR = 4;   // operations.ANSWER_KINDS: hits, ..., error

void refused(Answers &a) {
    a.kind.push_back(static_cast<uint64_t>(ERROR));
    a.count.push_back(static_cast<uint64_t>(-1LL));
    a.value0.push_back(wordOf(NAN));
    a.value1.push_back(wordOf(NAN));
}

void hits(Answers &a, int count, float t1, float t2) {
    a.kind.push_back(static_cast<uint64_t>(HITS));
    a.count.push_back(static_cast<uint64_t>(static_cast<long long>(count)));
    a.value0.push_back(wordOf(static_cast<double>(t1)));
    a.value1.push_back(wordOf(static_cast<double>(t2)));
}

Answers solve(const std::string &operation, const Inputs &in, long long count) {
    const auto &normalize = in.column("normalize", "<i8");
    std::vector<float> o[3], d[3], v[3];
    for (int k = 0; k < 3; ++k) {
        o[k] = floats(in, "origin" + std::to_string(k));
        d[k] = floats(in, "direction" + std::to_string(k));
        v[k] = floats(in, (operation == "sphere" ? "center" : "normal") + std::to_string(k));
    }
    std::vector<float> s = floats(in, operation == "sphere" ? "radius" : "distance");
    Answers a;
    for (long long i = 0; i < count; ++i) {
        try {
            Ray r(Vector3F(o[0][i], o[1][i], o[2][i]), Vector3F(d[0][i], d[1][i], d[2][i]), normalize[i] == 1);
            Vector3F V(v[0][i], v[1][i], v[2][i]);
            if (operation == "sphere") {
                float t1, t2;
                int n = Sphere(V, s[i]).getIntersections(r, t1, t2);
                hits(a, n, t1, t2);
            } else {   // the plane: its t, or NO_INTERSECTION, as driver.cc answers and the runner reads it
                float t = Plane(s[i], V).intersection(r);
                hits(a, t == NO_INTERSECTION ? 0 : 1, t, NO_INTERSECTION);
            }
        } catch (const std::invalid_argument &) {
            refused(a);
        }
    }
    return a;
}

// ---- writing the answers directory ----

const char *CASE_FIELDS[] = {"family", "seed", "precision", "count", "first_serial", "last_serial"};

std::string scalar(const Json &j) {
    return j.kind == Json::String ? quoted(j.text) : j.text;
}

void writeAnswers(const fs::path &out, const Json &manifest, const Answers &a) {
    std::map<std::string, const std::vector<uint64_t> *> byName = {
        {"kind", &a.kind}, {"count", &a.count}, {"value0", &a.value0}, {"value1", &a.value1}};
    fs::path parent = out.parent_path().empty() ? fs::path(".") : out.parent_path();
    if (fs::exists(out)) {
        bool ours = fs::is_directory(out) && fs::exists(out / "manifest.json");
        if (ours) {
            try {
                Json found = readJson(out / "manifest.json");
                const Json *format = found.find("format");
                ours = format && format->text == "scenery-bulk-answers";
            } catch (const Failure &) {
                ours = false;
            }
        }
        if (!ours) throw Failure{out.string() + " exists and is not an answers directory; give a new one"};
    }
    fs::create_directories(parent);
    fs::path tmp = parent / ("." + out.filename().string() + ".tmp-" + std::to_string(getpid()));
    fs::remove_all(tmp);
    fs::create_directory(tmp);
    std::ostringstream m;
    m << "{\n \"format\": \"scenery-bulk-answers\",\n \"format_version\": 1,\n";
    for (const char *field : CASE_FIELDS) {
        const Json *j = manifest.find(field);
        if (!j) throw Failure{"manifest.json: no field '" + std::string(field) + "'"};
        m << " \"" << field << "\": " << scalar(*j) << ",\n";
    }
    m << " \"implementation\": \"conformance/clients/cpp batch, SCENERY_STABLE=" << SCENERY_STABLE << "\",\n";
    m << " \"columns\": [";
    bool first = true;
    for (const Json &c : manifest.at("answers", Json::Array, "manifest.json").items) {
        const std::string &name = c.at("name", Json::String, "an answer column").text;
        auto found = byName.find(name);
        if (found == byName.end()) throw Failure{"this client does not answer the column '" + name + "'"};
        const std::string &file = c.at("file", Json::String, name).text;
        const std::string &descr = c.at("dtype", Json::String, name).text;
        writeNpy(tmp / file, descr, *found->second);
        m << (first ? "\n" : ",\n") << "  {\"name\": " << quoted(name) << ", \"file\": " << quoted(file)
          << ", \"role\": \"answer\", \"meaning\": " << quoted(c.at("meaning", Json::String, name).text)
          << ", \"dtype\": " << quoted(descr) << ", \"shape\": [" << found->second->size() << "]}";
        first = false;
    }
    m << "\n ]\n}\n";
    std::ofstream(tmp / "manifest.json") << m.str();
    if (fs::exists(out)) {
        fs::path old = parent / ("." + out.filename().string() + ".old-" + std::to_string(getpid()));
        fs::rename(out, old);
        fs::rename(tmp, out);
        fs::remove_all(old);
    } else {
        fs::rename(tmp, out);
    }
}

}  // namespace

int main(int argc, char **argv) {
    if (argc != 3) {
        std::cerr << "usage: " << argv[0] << " EXPORT_DIR ANSWERS_DIR\n"
                  << "  EXPORT_DIR: written by 'scenery bulk export --precision binary32 ...' (a sphere or plane family)\n"
                  << "  ANSWERS_DIR: written here, for 'scenery bulk grade EXPORT_DIR ANSWERS_DIR'\n";
        return 2;
    }
    try {
        fs::path dir = argv[1];
        Json manifest = readJson(dir / "manifest.json");
        if (manifest.kind != Json::Object || !manifest.find("format") ||
            manifest.find("format")->text != "scenery-bulk")
            throw Failure{(dir / "manifest.json").string() + " is not a bulk export's manifest"};
        const std::string &precision = manifest.at("precision", Json::String, "manifest.json").text;
        if (precision != "binary32")
            throw Failure{"the export is at " + precision + "; the lab's classes compute in float: "
                          "export with --precision binary32"};
        const std::string &operation = manifest.at("operation", Json::String, "manifest.json").text;
        if (operation != "sphere" && operation != "plane")
            throw Failure{"operation '" + operation + "': this client answers sphere and plane exports"};
        long long count = std::stoll(manifest.at("count", Json::Number, "manifest.json").text);
        Inputs inputs(dir, manifest, count);
        writeAnswers(argv[2], manifest, solve(operation, inputs, count));
    } catch (const Failure &f) {
        std::cerr << "error: " << f.what << '\n';
        return 2;
    } catch (const fs::filesystem_error &e) {
        std::cerr << "error: " << e.what() << '\n';
        return 2;
    }
    return 0;
}
