// The sky: a gradient from horizon to zenith and the sun's disc, radiance
// along a world-space direction (needs lib/frame.glsl). `disc` weighs the
// disc: 1 where the sky is seen, and where it is reflected 1 -
// frame.sun_colour.w, which is 1 when the frame draws the glint (the glint
// pass reflects the sun instead, over the slopes' lobe).
vec3 sky_radiance(vec3 dir, float disc) {
    vec3 d = normalize(dir);
    float up = clamp(d.y, 0.0, 1.0);
    vec3 colour = mix(frame.sky_horizon.rgb, frame.sky_zenith.rgb, sqrt(up));
    float sun = max(dot(d, frame.sun_direction.xyz), 0.0);
    // A disc of about 0.6 degrees and a soft halo around it.
    // sun^400 by repeated squaring (256 + 128 + 16), cheaper than pow.
    float s16 = sun * sun; s16 *= s16; s16 *= s16; s16 *= s16;
    float s128 = s16 * s16; s128 *= s128; s128 *= s128;
    float halo = s128 * s128 * s128 * s16;
    colour += frame.sun_colour.rgb * (smoothstep(0.99994, 0.99997, sun) * (20.0 * disc) + halo * 0.6);
    return colour;
}
