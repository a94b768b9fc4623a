// Scenes: objects and lights, owned, in insertion order (spec/07-scene.md).
#ifndef SCENERY_SCENE_H
#define SCENERY_SCENE_H

#include <vector>

#include "point_light.h"
#include "scene_object.h"

class Scene {
    std::vector<SceneObject *> objects;
    std::vector<PointLight *> lights;

public:
    Scene() {}
    ~Scene();                              // deletes every object and light
    Scene(const Scene &) = delete;         // one owner per pointer
    Scene &operator=(const Scene &) = delete;

    // The scene takes ownership; a null pointer throws (the lab's assert).
    void addObject(SceneObject *obj);
    void addLight(PointLight *light);

    int numObjects() const { return static_cast<int>(objects.size()); }
    const SceneObject &getObject(int i) const { return *objects.at(i); }
    int numLights() const { return static_cast<int>(lights.size()); }
    const PointLight &getLight(int i) const { return *lights.at(i); }

    // The index of the object with the smallest valid t (stored in t), the
    // first added on ties; -1 (t = NO_INTERSECTION) when the ray meets nothing.
    int closestHit(const Ray &r, float &t) const;
};

#endif
