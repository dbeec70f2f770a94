/* SPDX-License-Identifier: MIT
 *
 * PhysicsWorld.advance's hold loop in C: the same chipmunk calls in the same order, reached
 * through pointers into pymunk's own chipmunk build, so one foreign call replaces four per
 * physics step.  Built with the ray caster by sim/lidar_native.py (-ffp-contract=off: v * cos(a)
 * rounds as Python's does); sim/physics.py keeps the Python loop when it does not build.
 */
#include <math.h>
#include <stdint.h>

typedef struct {
    double x, y;
} ph_vect_t; /* chipmunk's cpVect */

typedef void (*ph_step_fn)(void *space, double dt);
typedef void (*ph_set_velocity_fn)(void *body, ph_vect_t velocity);
typedef void (*ph_set_angular_velocity_fn)(void *body, double omega);
typedef double (*ph_get_angle_fn)(void *body);

typedef struct {
    ph_step_fn step;                              /* cpSpaceStep */
    ph_set_velocity_fn set_velocity;              /* cpBodySetVelocity */
    ph_set_angular_velocity_fn set_angular_velocity; /* cpBodySetAngularVelocity */
    ph_get_angle_fn get_angle;                    /* cpBodyGetAngle */
    void *space;
    void *body;
    double dt;
} ph_hold_t;

/* Hold (v, omega) for n steps.  Without rotation the heading cannot change within the hold
 * (contacts with a frictionless circle exert no torque), so the velocity vector is computed
 * once; it is still re-imposed every step because contacts alter it. */
void ph_advance(const ph_hold_t *h, double v, double omega, int64_t n) {
    int64_t i;
    if (omega == 0.0 || v == 0.0) {
        const double a = h->get_angle(h->body);
        ph_vect_t vel = {0.0, 0.0};
        if (v != 0.0) {
            vel.x = v * cos(a);
            vel.y = v * sin(a);
        }
        for (i = 0; i < n; i++) {
            h->set_velocity(h->body, vel);
            h->set_angular_velocity(h->body, omega);
            h->step(h->space, h->dt);
        }
        return;
    }
    for (i = 0; i < n; i++) {
        const double a = h->get_angle(h->body);
        ph_vect_t vel;
        vel.x = v * cos(a);
        vel.y = v * sin(a);
        h->set_velocity(h->body, vel);
        h->set_angular_velocity(h->body, omega);
        h->step(h->space, h->dt);
    }
}
