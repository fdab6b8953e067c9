// Two-sided Blinn-Phong shading factors (scenes/README.md [lighting]): k_d multiplies the transfer
// function's colour, k_s adds white. Mirrors src/reference/lighting.cpp.
#ifndef VMLS_SHADING_GLSL
#define VMLS_SHADING_GLSL

vec2 shadeFactors(vec3 gradient, vec3 dir) {
    if (kLighting == VMLS_LIGHTING_OFF) return vec2(1.0, 0.0);
    vec4 m = params.material;
    float g = length(gradient);
    if (!(g >= params.shadingMisc.x) || g == 0.0) return vec2(m.x + m.y, 0.0);
    vec3 n = gradient / g;
    vec3 v = -dir;
    float kd = m.x, ks = 0.0;
    if (params.lightInfo.x != 0u) {
        float nl = abs(dot(n, v));  // headlight: l = h = v
        kd += m.y * nl;
        ks += m.z * pow(nl, m.w);
    }
    for (uint i = 0u; i < params.lightInfo.y; ++i) {
        vec4 light = params.lights[i];
        kd += light.w * m.y * abs(dot(n, light.xyz));
        vec3 h = light.xyz + v;
        float len = length(h);
        if (len > 1e-12) ks += light.w * m.z * pow(abs(dot(n, h / len)), m.w);
    }
    return vec2(kd, ks);
}

#endif
