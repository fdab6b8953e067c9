// Preintegration table lookups (Sec. 4.1, 5): bilinear in (s_front, s_back) per level, and
// segments of arbitrary length composed from the table lengths. Mirrors preint/preint_table.cpp.
#ifndef VMLS_PREINT_GLSL
#define VMLS_PREINT_GLSL

layout(set = 0, binding = VMLS_BINDING_TABLES) uniform samplerBuffer preintTables;

vec4 composeFrontToBack(vec4 front, vec4 back) {
    return front + (1.0 - front.a) * back;  // Eq. 14, 15
}

// Entry index of the lower corner of the cell holding (sFront, sBack) in a level's table, and
// the bilinear weights inside it (clamped to the range), as PreintTables::lookup.
int tableCell(int level, float sFront, float sBack, out float fF, out float fB) {
    int n = int(params.tableInfo.x);
    float scale = float(n - 1) / (params.tableRange.y - params.tableRange.x);
    float xf = clamp((sFront - params.tableRange.x) * scale, 0.0, float(n - 1));
    float xb = clamp((sBack - params.tableRange.x) * scale, 0.0, float(n - 1));
    int iF = min(int(floor(xf)), n - 2);
    int iB = min(int(floor(xb)), n - 2);
    fF = xf - float(iF);
    fB = xb - float(iB);
    return (level * n + iB) * n + iF;
}

vec4 tableLookup(int level, float sFront, float sBack) {
    int n = int(params.tableInfo.x);
    float fF, fB;
    int base = tableCell(level, sFront, sBack, fF, fB);
    vec4 t00 = texelFetch(preintTables, base);
    vec4 t10 = texelFetch(preintTables, base + 1);
    vec4 t01 = texelFetch(preintTables, base + n);
    vec4 t11 = texelFetch(preintTables, base + n + 1);
    return mix(mix(t00, t10, fF), mix(t01, t11, fF), fB);
}

// Weighted tables (lighting): two texels per entry, front (Cf.rgb, Af) and back (Cb.rgb, Ab).
void tableLookupWeighted(int level, float sFront, float sBack, out vec4 front, out vec4 back) {
    int n = int(params.tableInfo.x);
    float fF, fB;
    int base = 2 * tableCell(level, sFront, sBack, fF, fB);
    int row = 2 * n;
    front = mix(mix(texelFetch(preintTables, base), texelFetch(preintTables, base + 2), fF),
                mix(texelFetch(preintTables, base + row), texelFetch(preintTables, base + row + 2), fF), fB);
    back = mix(mix(texelFetch(preintTables, base + 1), texelFetch(preintTables, base + 3), fF),
               mix(texelFetch(preintTables, base + row + 1), texelFetch(preintTables, base + row + 3), fF), fB);
}

// Shaded interval (Lum et al. 2004): k_dF Cf + k_dB Cb + k_sF Af + k_sB Ab, alpha = Af + Ab;
// kFront, kBack = (k_d, k_s) at the ends.
vec4 shadeInterval(vec4 front, vec4 back, vec2 kFront, vec2 kBack) {
    return vec4(kFront.x * front.rgb + kBack.x * back.rgb + vec3(kFront.y * front.a + kBack.y * back.a),
                front.a + back.a);
}

// Shading factors of an interval from its ends: interpolated, or the back end's for both
// (one normal per interval) when lighting is not preintegrated.
vec2 frontShading(vec2 kFront, vec2 kBack) {
    return params.lightInfo.z != 0u ? kFront : kBack;
}

// One table-length interval, shaded when lighting is on.
vec4 intervalLookup(int level, float sFront, float sBack, vec2 kFront, vec2 kBack) {
    if (kLighting == VMLS_LIGHTING_OFF) return tableLookup(level, sFront, sBack);
    vec4 front, back;
    tableLookupWeighted(level, sFront, sBack, front, back);
    return shadeInterval(front, back, frontShading(kFront, kBack), kBack);
}

// A segment of length r in (0, l_0] (lengths in units) with shading factors kFront, kBack at its
// ends: full length is one lookup; a clipped one is split into table lengths, largest first, with
// the scalar and the shading factors interpolated at the split points; the remainder below the
// smallest length uses that table with opacity correction (shading is linear in the integrals,
// so scaling the shaded colour by alpha'/alpha scales all four). Mirrors
// PreintTables::lookupLength and lookupLengthShaded.
vec4 segmentLookup(float sFront, float sBack, float r, vec2 kFront, vec2 kBack) {
    if (kLighting != VMLS_LIGHTING_OFF) kFront = frontShading(kFront, kBack);
    float l0 = params.tableRange.z;
    int levels = int(params.tableInfo.y);
    if (r <= 0.0) return vec4(0.0);
    if (r >= l0 * (1.0 - 1e-4)) return intervalLookup(0, sFront, sBack, kFront, kBack);
    vec4 acc = vec4(0.0);
    float pos = 0.0;
    float lj = l0;
    for (int j = 1; j < levels; ++j) {
        lj *= 0.5;
        if (r - pos >= lj) {
            float a = pos / r;
            float b = (pos + lj) / r;
            acc = composeFrontToBack(acc, intervalLookup(j, mix(sFront, sBack, a), mix(sFront, sBack, b),
                                                         mix(kFront, kBack, a), mix(kFront, kBack, b)));
            pos += lj;
        }
    }
    float rem = r - pos;
    if (rem > 0.0) {
        float lLast = l0 * exp2(-float(levels - 1));
        float a = pos / r;
        vec4 p = intervalLookup(levels - 1, mix(sFront, sBack, a), sBack, mix(kFront, kBack, a), kBack);
        float k = rem / lLast;
        float alpha = 1.0 - pow(max(1.0 - p.a, 0.0), k);
        vec3 c = p.a > 1e-12 ? p.rgb * (alpha / p.a) : p.rgb * k;
        acc = composeFrontToBack(acc, vec4(c, alpha));
    }
    return acc;
}

#endif
