#include "scene.h"

#include <algorithm>

namespace {
struct Delete {
    template <class T> void operator()(T *p) const { delete p; }
};
}  // namespace

Scene::~Scene() {
    std::for_each(objects.begin(), objects.end(), Delete());
    std::for_each(lights.begin(), lights.end(), Delete());
}

void Scene::addObject(SceneObject *obj) {
    if (obj == nullptr) throw std::invalid_argument("obj must not be null");
    objects.push_back(obj);
}

void Scene::addLight(PointLight *light) {
    if (light == nullptr) throw std::invalid_argument("light must not be null");
    lights.push_back(light);
}

int Scene::closestHit(const Ray &r, float &t) const {
    int best = -1;
    t = NO_INTERSECTION;
#if SCENERY_STABLE == 2
    // spec/16, "The closest hit": each t rounded once, so a smaller t is a
    // smaller exact t; a tie of rounded t is settled by the exact t, and an
    // exact tie goes to the first added (decision 6).
    ExactHit bestHit;
    const bool exact = roundedExactOnly();   // then every pair is compared exactly
    for (int i = 0; i < numObjects(); ++i) {
        ExactHit hit;
        float ti = objects[i]->firstHit(r, hit);
        if (ti >= 0 && (best == -1 || (!exact && ti < t)
                        || ((exact || ti == t) && compareHits(r.getOrigin(), r.getGivenDirection(), hit, bestHit) < 0))) {
            best = i;
            t = ti;
            bestHit = hit;
        }
    }
    return best;
#endif
    for (int i = 0; i < numObjects(); ++i) {
        float ti = objects[i]->intersection(r);
        // Skip misses (NO_INTERSECTION is -1: a plain min would pick it);
        // strict < keeps the first-added object on ties.
        if (ti >= 0 && (best == -1 || ti < t)) {
            best = i;
            t = ti;
        }
    }
    return best;
}
