// The lab's classes behind the runner's answer protocol (spec/09, 'The answer protocol').
//
// Reads case lines on stdin, writes one answer line per case on stdout.
// Numbers are read with strtof (hex floats exactly) and written with %.9g,
// which round-trips every float.  Inputs the classes refuse (they throw
// std::invalid_argument) are answered 'ID error'; a line the driver cannot
// parse is reported on stderr and left unanswered.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "plane.h"
#include "ray.h"
#include "scene.h"
#include "sphere.h"

namespace {

struct ParseError {
    std::string what;
};

class Fields {
    std::vector<std::string> words;
    size_t next = 0;

public:
    explicit Fields(const std::string &line) {
        std::istringstream in(line);
        for (std::string w; in >> w;) words.push_back(w);
    }
    bool empty() const { return words.empty(); }
    std::string word() {
        if (next >= words.size()) throw ParseError{"line ends early"};
        return words[next++];
    }
    float number() {
        std::string w = word();
        char *end = nullptr;
        errno = 0;
        float v = std::strtof(w.c_str(), &end);   // ERANGE for subnormals is fine: v is exact
        if (end == w.c_str() || *end != '\0') throw ParseError{"'" + w + "' is not a number"};
        return v;
    }
    Vector3F vector() {
        float x = number(), y = number();
        return Vector3F(x, y, number());
    }
    void finish() const {
        if (next != words.size()) throw ParseError{"extra fields at the end"};
    }
};

std::string show(float x) {
    char buffer[32];
    // %.9g names a float uniquely: strtof reads it back as x, and so does the
    // runner's strict grade at binary32 (spec/11, 'A strict grade').
    std::snprintf(buffer, sizeof buffer, "%.9g", static_cast<double>(x));
    return buffer;
}

Ray readRay(Fields &in) {
    std::string normalize = in.word();
    if (normalize != "0" && normalize != "1") throw ParseError{"NORMALIZE must be 0 or 1"};
    Vector3F P = in.vector();
    Vector3F D = in.vector();
    return Ray(P, D, normalize == "1");
}

std::string sphereCase(Fields &in) {
    Ray r = readRay(in);
    Vector3F C = in.vector();
    float radius = in.number();
    in.finish();
    float t1, t2;
    int count = Sphere(C, radius).getIntersections(r, t1, t2);
    return std::to_string(count) + " " + show(t1) + " " + show(t2);
}

std::string planeCase(Fields &in) {
    Ray r = readRay(in);
    Vector3F N = in.vector();
    float d = in.number();
    in.finish();
    return show(Plane(d, N).intersection(r));
}

std::string pointAtCase(Fields &in) {
    Ray r = readRay(in);
    float t = in.number();
    in.finish();
    Vector3F X = r.getPointAtT(t);
    return show(X.x) + " " + show(X.y) + " " + show(X.z);
}

std::string sceneCase(Fields &in) {
    Ray r = readRay(in);
    std::string n = in.word();
    char *end = nullptr;
    long count = std::strtol(n.c_str(), &end, 10);
    if (*end != '\0' || count < 0) throw ParseError{"N must be a count"};
    Scene scene;
    for (long i = 0; i < count; ++i) {
        std::string kind = in.word();
        Vector3F v = in.vector();
        float s = in.number();
        if (kind == "sphere")
            scene.addObject(new Sphere(v, s));
        else if (kind == "plane")
            scene.addObject(new Plane(s, v));
        else
            throw ParseError{"unknown object '" + kind + "'"};
    }
    in.finish();
    float t;
    int index = scene.closestHit(r, t);
    if (index < 0) return "-1 -1";
    std::string answer = std::to_string(index) + " " + show(t);
    try {   // the normal at the hit; left out if the point or the normal is undefined
#if SCENERY_STABLE == 2
        Vector3F n = scene.getObject(index).getHitNormal(r);   // at the exact hit, rounded once
#else
        Vector3F n = scene.getObject(index).getSurfaceNormal(r.getPointAtT(t));
#endif
        answer += " " + show(n.x) + " " + show(n.y) + " " + show(n.z);
    } catch (const std::invalid_argument &) {
    }
    return answer;
}

// normal_at ID sphere Cx Cy Cz r Xx Xy Xz | normal_at ID plane Nx Ny Nz d Xx Xy Xz
std::string normalAtCase(Fields &in) {
    std::string kind = in.word();
    Vector3F v = in.vector();
    float s = in.number();
    Vector3F X = in.vector();
    in.finish();
    Vector3F n;
    if (kind == "sphere")
        n = Sphere(v, s).getSurfaceNormal(X);
    else if (kind == "plane")
        n = Plane(s, v).getSurfaceNormal(X);
    else
        throw ParseError{"unknown object '" + kind + "'"};
    return show(n.x) + " " + show(n.y) + " " + show(n.z);
}

}  // namespace

int main() {
    std::ios::sync_with_stdio(false);
#if SCENERY_STABLE == 2
    // SCENERY_RUNGS set: one line 'rung ID NAME' on stderr per sphere case, the
    // rung of spec/15 that settled it (tests/test_runner_cpp.py holds them to the reference's).
    const bool traceRungs = std::getenv("SCENERY_RUNGS") != nullptr;
#endif
    std::string line;
    long number = 0;
    while (std::getline(std::cin, line)) {
        ++number;
        Fields in(line);
        if (in.empty() || line[0] == '#') continue;
        std::string operation, id;
        try {
            operation = in.word();
            id = in.word();
            std::string answer;
            try {
                if (operation == "sphere") {
                    answer = sphereCase(in);
#if SCENERY_STABLE == 2
                    if (traceRungs) std::cerr << "rung " << id << ' ' << Sphere::lastRung() << '\n';
#endif
                } else if (operation == "plane")
                    answer = planeCase(in);
                else if (operation == "point_at")
                    answer = pointAtCase(in);
                else if (operation == "scene")
                    answer = sceneCase(in);
                else if (operation == "normal_at")
                    answer = normalAtCase(in);
                else
                    throw ParseError{"unknown operation '" + operation + "'"};
            } catch (const std::invalid_argument &) {
                answer = "error";
            }
            std::cout << id << ' ' << answer << '\n';
        } catch (const ParseError &e) {
            std::cerr << "line " << number << " (" << id << "): " << e.what << '\n';
        }
    }
    return 0;
}
