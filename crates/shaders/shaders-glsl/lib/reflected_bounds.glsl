// The boxes around everything the scene places above the water, every one
// standing on the water (crates/waterline/src/passes/frame.rs `march_fixed_constants`:
// MARCH_BOXES, 24, of them), baked into the pipeline as specialization
// constants: they do not depend on the camera, so they are fixed for a
// renderer's life. water.frag gives them relative to the scene origin of
// `frame.eye_from_origin`; the optics test eye-relative. BOX(n) declares
// box n's, constant_id 5n to 5n + 4: min x, min z, max x, max z, top.
#define BOX(n) layout(constant_id = 5 * n) const float B##n##_min_x = 0.0; \
    layout(constant_id = 5 * n + 1) const float B##n##_min_z = 0.0; \
    layout(constant_id = 5 * n + 2) const float B##n##_max_x = 0.0; \
    layout(constant_id = 5 * n + 3) const float B##n##_max_z = 0.0; \
    layout(constant_id = 5 * n + 4) const float B##n##_top = 0.0;
BOX(0) BOX(1) BOX(2) BOX(3) BOX(4) BOX(5) BOX(6) BOX(7)
BOX(8) BOX(9) BOX(10) BOX(11) BOX(12) BOX(13) BOX(14) BOX(15)
BOX(16) BOX(17) BOX(18) BOX(19) BOX(20) BOX(21) BOX(22) BOX(23)
#define MARCH_BOX(n) vec4(B##n##_min_x, B##n##_min_z, B##n##_max_x, B##n##_max_z)
#define MARCH_TOP(n) B##n##_top

#define ADD_BOX(n) span = wl_add_to_span(span, wl_standing_box_interval(origin, inv, MARCH_BOX(n), MARCH_TOP(n)));

// The part of R' (from P on the water, in the boxes' space) that can meet
// anything they hold: from where it first enters a box to where it last leaves one; a
// miss (x > y) where it enters none. A falling ray is taken as rising very
// slowly (wl_safe_inverse_direction): it can only be given a longer span.
// Straight-line code: one slab test per box, no reads. crates/scene/src/optics.rs
// `reflected_span`; tests/optics_gpu.rs runs this one with harbor's boxes.
vec2 reflected_span(vec3 origin, vec3 dir, float sky) {
    vec3 inv = wl_safe_inverse_direction(dir);
    vec2 span = vec2(sky, 0.0);
    ADD_BOX(0) ADD_BOX(1) ADD_BOX(2) ADD_BOX(3) ADD_BOX(4) ADD_BOX(5) ADD_BOX(6) ADD_BOX(7)
    ADD_BOX(8) ADD_BOX(9) ADD_BOX(10) ADD_BOX(11) ADD_BOX(12) ADD_BOX(13) ADD_BOX(14) ADD_BOX(15)
    ADD_BOX(16) ADD_BOX(17) ADD_BOX(18) ADD_BOX(19) ADD_BOX(20) ADD_BOX(21) ADD_BOX(22) ADD_BOX(23)
    return span;
}
