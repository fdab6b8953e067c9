// Preintegration table lookups (Sec. 4.1, 5): bilinear in (s_front, s_back) per level, and
// segments of arbitrary length composed from the table lengths. Mirrors preint/preint_table.cpp.
#ifndef VMLS_PREINT_GLSL
#define VMLS_PREINT_GLSL

layout(set = 0, binding = VMLS_BINDING_TABLES) uniform samplerBuffer preintTables;

vec4 composeFrontToBack(vec4 front, vec4 back) {
    return front + (1.0 - front.a) * back;  // Eq. 14, 15
}

vec4 tableLookup(int level, float sFront, float sBack) {
    int n = int(params.tableInfo.x);
    float scale = float(n - 1) / (params.tableRange.y - params.tableRange.x);
    float xf = clamp((sFront - params.tableRange.x) * scale, 0.0, float(n - 1));
    float xb = clamp((sBack - params.tableRange.x) * scale, 0.0, float(n - 1));
    int iF = min(int(floor(xf)), n - 2);
    int iB = min(int(floor(xb)), n - 2);
    float fF = xf - float(iF);
    float fB = xb - float(iB);
    int base = (level * n + iB) * n + iF;
    vec4 t00 = texelFetch(preintTables, base);
    vec4 t10 = texelFetch(preintTables, base + 1);
    vec4 t01 = texelFetch(preintTables, base + n);
    vec4 t11 = texelFetch(preintTables, base + n + 1);
    return mix(mix(t00, t10, fF), mix(t01, t11, fF), fB);
}

// A segment of length r in (0, l_0] (lengths in units): full length is one lookup; a clipped one is
// split into table lengths, largest first, with the scalar interpolated at the split points; the
// remainder below the smallest length uses that table with opacity correction.
vec4 segmentLookup(float sFront, float sBack, float r) {
    float l0 = params.tableRange.z;
    int levels = int(params.tableInfo.y);
    if (r <= 0.0) return vec4(0.0);
    if (r >= l0 * (1.0 - 1e-4)) return tableLookup(0, sFront, sBack);
    vec4 acc = vec4(0.0);
    float pos = 0.0;
    float lj = l0;
    for (int j = 1; j < levels; ++j) {
        lj *= 0.5;
        if (r - pos >= lj) {
            float a = pos / r;
            float b = (pos + lj) / r;
            acc = composeFrontToBack(acc, tableLookup(j, mix(sFront, sBack, a), mix(sFront, sBack, b)));
            pos += lj;
        }
    }
    float rem = r - pos;
    if (rem > 0.0) {
        float lLast = l0 * exp2(-float(levels - 1));
        vec4 p = tableLookup(levels - 1, mix(sFront, sBack, pos / r), sBack);
        float k = rem / lLast;
        float alpha = 1.0 - pow(max(1.0 - p.a, 0.0), k);
        vec3 c = p.a > 1e-12 ? p.rgb * (alpha / p.a) : p.rgb * k;
        acc = composeFrontToBack(acc, vec4(c, alpha));
    }
    return acc;
}

#endif
