// The boxes around everything the reflection map shows, every one standing
// on the water (src/passes/frame.rs `march_boxes`: MARCH_BOXES, 24, of
// them, eye-relative). The includer says where box n is:
// MARCH_BOX(n), a vec4 (min x, min z, max x, max z), and MARCH_TOP(n), its
// top. water.frag reads them from the frame's uniforms, so they follow the
// camera and the objects; optics_test.comp from specialization constants.

vec2 add_to_span(vec2 span, vec2 t) { return t.x <= t.y ? vec2(min(span.x, t.x), max(span.y, t.y)) : span; }
#define ADD_BOX(n) span = add_to_span(span, standing_box_interval(origin, inv, MARCH_BOX(n), MARCH_TOP(n)));

// The part of R' (from P on the water) that can meet anything the map
// shows: from where it first enters a box to where it last leaves one; a
// miss (x > y) where it enters none. A falling ray is taken as rising very
// slowly (safe_inverse_direction): it can only be given a longer span.
// Straight-line code: one slab test per box, no reads. src/optics.rs
// `reflected_span`; tests/optics_gpu.rs runs this one with harbor's boxes.
vec2 reflected_span(vec3 origin, vec3 dir, float sky) {
    vec3 inv = safe_inverse_direction(dir);
    vec2 span = vec2(sky, 0.0);
    ADD_BOX(0) ADD_BOX(1) ADD_BOX(2) ADD_BOX(3) ADD_BOX(4) ADD_BOX(5) ADD_BOX(6) ADD_BOX(7)
    ADD_BOX(8) ADD_BOX(9) ADD_BOX(10) ADD_BOX(11) ADD_BOX(12) ADD_BOX(13) ADD_BOX(14) ADD_BOX(15)
    ADD_BOX(16) ADD_BOX(17) ADD_BOX(18) ADD_BOX(19) ADD_BOX(20) ADD_BOX(21) ADD_BOX(22) ADD_BOX(23)
    return span;
}
