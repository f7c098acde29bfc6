// scene_brdf.h - the sample's materials: Lambert diffuse + GGX microfacet specular, and the
// procedural variation (checker albedo/roughness, a procedural normal perturbation).
// One text for GLSL, HLSL and C++ (include pdfsim's entry and scene_layout.h first).
//
// Conventions (also docs/scenes.md):
//   - roughness is perceptual; the GGX alpha is roughness^2 (Burley 2012, "Physically-Based
//     Shading at Disney"; UE4, Filament), with roughness clamped to >= SCENE_MIN_ROUGHNESS;
//   - GGX / Trowbridge-Reitz distribution D (Walter et al. 2007, eq. 33);
//   - Smith masking-shadowing, height-correlated form G2 = 1 / (1 + Lambda(v) + Lambda(l))
//     (Heitz 2014, "Understanding the Masking-Shadowing Function", eq. 99), GGX Lambda (eq. 86);
//   - Schlick Fresnel F = F0 + (F90 - F0)(1 - v.h)^5, F90 = saturate(50 F0) (Schlick 1994; the F90
//     factor as in Unreal Engine 4, so f0 = 0 and metallic = 0 is exactly Lambertian);
//   - F0 = lerp(dielectric f0, base colour, metallic);
//     diffuse = base colour (1 - metallic) (1 - F(n.l)) (1 - F(n.v)) / pi (what the interface
//     transmits in and out; symmetric, as in Ashikhmin and Shirley 2000's coupled diffuse term);
//   - f = diffuse + D G2 F / (4 |n.l| |n.v|), zero when l or v is below the shading normal's
//     horizon. Single scattering: rough metals lose energy (a white metal of roughness 1 reflects
//     0.31 at normal incidence), and the diffuse weighting is approximate (tests/sample_scene
//     measures the directional albedo by quadrature and states the bounds it checks).
#ifndef SCENE_BRDF_H
#define SCENE_BRDF_H

#ifndef SCENE_LAYOUT_H
#error "scene_brdf.h: include scene_layout.h first"
#endif

// Smallest perceptual roughness used: alpha >= 0.045^2 = 0.002025 keeps D's peak 1/(pi alpha^2)
// finite in fp32 (Filament's MIN_PERCEPTUAL_ROUGHNESS for highp, google/filament shaders).
PDFSIM_CONST pdfsim_float SCENE_MIN_ROUGHNESS = 0.045f;

// A material evaluated at one surface point (after the procedural variation).
struct SceneShadingMaterial
{
    pdfsim_float3 base_color;  // linear RGB [0, 1]
    pdfsim_float roughness;    // perceptual, [SCENE_MIN_ROUGHNESS, 1]
    pdfsim_float metallic;     // [0, 1]
    pdfsim_float f0;           // dielectric F0 [0, 1]
};

// GGX alpha from perceptual roughness (alpha = roughness^2, clamped roughness).
PDFSIM_FUNC pdfsim_float scene_ggx_alpha(pdfsim_float roughness)
{
    pdfsim_float r = pdfsim_clamp_finite(roughness, SCENE_MIN_ROUGHNESS, 1.0f);
    return r * r;
}

// GGX normal distribution D(h) (1 / sr; projected: integral of D cos_h = 1) from cos_h = n.h and
// sin2_h = |n x h|^2. Taking sin^2 from the cross product rather than 1 - cos^2 keeps fp32 exact
// enough for sharp lobes: at alpha = 0.002, 1 - cos^2 loses ~3 % of its digits to cancellation
// (measured here: a 1.2 % excess in the directional albedo of a smooth metal before this form).
PDFSIM_FUNC pdfsim_float scene_ggx_d(pdfsim_float alpha, pdfsim_float cos_h, pdfsim_float sin2_h)
{
    if (!(cos_h > 0.0f)) return 0.0f;
    pdfsim_float a2 = alpha * alpha;
    pdfsim_float t = cos_h * cos_h * a2 + max(sin2_h, 0.0f);  // = cos^2 (a2 + tan^2) > 0
    return a2 / (PDFSIM_PI * t * t);
}

// Smith Lambda of GGX for a direction at cosine `c` to the normal (Heitz 2014 eq. 86):
// Lambda = (-1 + sqrt(1 + alpha^2 tan^2)) / 2.
PDFSIM_FUNC pdfsim_float scene_smith_lambda(pdfsim_float alpha, pdfsim_float c)
{
    if (!(c > 0.0f)) return 0.0f;
    pdfsim_float c2 = min(c * c, 1.0f);
    pdfsim_float tan2 = (1.0f - c2) / c2;
    return 0.5f * (sqrt(1.0f + alpha * alpha * tan2) - 1.0f);
}

// Smith masking G1 = 1 / (1 + Lambda) (for directions above the horizon).
PDFSIM_FUNC pdfsim_float scene_smith_g1(pdfsim_float alpha, pdfsim_float c)
{
    if (!(c > 0.0f)) return 0.0f;
    return 1.0f / (1.0f + scene_smith_lambda(alpha, c));
}

// Height-correlated masking-shadowing G2 = 1 / (1 + Lambda(v) + Lambda(l)) (Heitz 2014 eq. 99).
PDFSIM_FUNC pdfsim_float scene_smith_g2(pdfsim_float alpha, pdfsim_float cos_v, pdfsim_float cos_l)
{
    if (!(cos_v > 0.0f) || !(cos_l > 0.0f)) return 0.0f;
    return 1.0f / (1.0f + scene_smith_lambda(alpha, cos_v) + scene_smith_lambda(alpha, cos_l));
}

// Schlick's Fresnel F = F0 + (F90 - F0)(1 - c)^5 with F90 = saturate(50 F0) per channel: reflectances
// below 2 % exist in no real material and are read as shadowing, as in Unreal Engine 4's F_Schlick
// (Karis 2013, "Real Shading in Unreal Engine 4"). F90 = 1 for F0 >= 0.02 (Schlick 1994), and
// F0 = 0 gives F = 0: a pure Lambertian surface (metallic 0, f0 0), which the renderer's reference
// test compares with the closed form.
PDFSIM_FUNC pdfsim_float3 scene_fresnel_schlick(pdfsim_float3 f0, pdfsim_float cos_d)
{
    pdfsim_float m = 1.0f - pdfsim_saturate(cos_d);
    pdfsim_float m2 = m * m;
    pdfsim_float w = m2 * m2 * m;
    pdfsim_float3 f90 = pdfsim_float3(pdfsim_saturate(50.0f * f0.x), pdfsim_saturate(50.0f * f0.y), pdfsim_saturate(50.0f * f0.z));
    return f0 + (f90 - f0) * w;
}

// f(v, l) * max(0, n.l): the BRDF times the cosine at the surface (1 / sr), for unit n, v (towards
// the viewer) and l (towards the light). Zero when v or l is below n's horizon.
PDFSIM_FUNC pdfsim_float3 scene_brdf_cos(SceneShadingMaterial m, pdfsim_float3 n, pdfsim_float3 v, pdfsim_float3 l)
{
    pdfsim_float cos_v = dot(n, v);
    pdfsim_float cos_l = dot(n, l);
    // NaN fails the comparisons; +Inf (non-finite input vectors) is refused explicitly.
    if (!(cos_v > 0.0f) || !(cos_l > 0.0f) || !pdfsim_is_finite(cos_v) || !pdfsim_is_finite(cos_l)) return pdfsim_float3(0.0f, 0.0f, 0.0f);
    pdfsim_float metallic = pdfsim_clamp_finite(m.metallic, 0.0f, 1.0f);
    pdfsim_float3 base = pdfsim_float3(pdfsim_clamp_finite(m.base_color.x, 0.0f, 1.0f),
                                       pdfsim_clamp_finite(m.base_color.y, 0.0f, 1.0f),
                                       pdfsim_clamp_finite(m.base_color.z, 0.0f, 1.0f));
    pdfsim_float f0d = pdfsim_clamp_finite(m.f0, 0.0f, 1.0f);
    pdfsim_float3 f0 = pdfsim_float3(f0d, f0d, f0d) * (1.0f - metallic) + base * metallic;
    pdfsim_float3 h = pdfsim_safe_normalize(v + l, n);
    pdfsim_float3 nxh = cross(n, h);
    pdfsim_float alpha = scene_ggx_alpha(m.roughness);
    pdfsim_float d = scene_ggx_d(alpha, dot(n, h), dot(nxh, nxh));
    pdfsim_float g = scene_smith_g2(alpha, cos_v, cos_l);
    pdfsim_float3 f = scene_fresnel_schlick(f0, dot(v, h));
    // D G F / (4 cos_v cos_l) * cos_l = D G F / (4 cos_v)
    pdfsim_float3 specular = f * (d * g / (4.0f * cos_v));
    // The diffuse layer gets what the interface transmits on the way in and out,
    // (1 - F(n.l)) (1 - F(n.v)): symmetric in v and l (reciprocal), and it keeps a white
    // dielectric at or below 1 at grazing view, where F(v.h)-style weights give up to 1.6
    // (measured here, tests/sample_scene).
    pdfsim_float3 t_in = pdfsim_float3(1.0f, 1.0f, 1.0f) - scene_fresnel_schlick(f0, cos_l);
    pdfsim_float3 t_out = pdfsim_float3(1.0f, 1.0f, 1.0f) - scene_fresnel_schlick(f0, cos_v);
    pdfsim_float3 diffuse = base * t_in * t_out * ((1.0f - metallic) * cos_l / PDFSIM_PI);
    return diffuse + specular;
}

// The material at a surface point with texture coordinates (u, v) (metres along the shape's
// surface, scene_layout.h): the checker alternates between the two cells' colour and roughness
// in squares of 1 / checker_scale metres.
PDFSIM_FUNC SceneShadingMaterial scene_material_at(SceneMaterial m, pdfsim_float u, pdfsim_float v)
{
    SceneShadingMaterial s;
    s.base_color = pdfsim_float3(m.albedo_roughness.x, m.albedo_roughness.y, m.albedo_roughness.z);
    s.roughness = pdfsim_clamp_finite(m.albedo_roughness.w, SCENE_MIN_ROUGHNESS, 1.0f);
    s.metallic = pdfsim_clamp_finite(m.specular.x, 0.0f, 1.0f);
    s.f0 = pdfsim_clamp_finite(m.specular.y, 0.0f, 1.0f);
    pdfsim_float scale = m.checker.x;
    if (scale > 0.0f && pdfsim_is_finite(scale) && pdfsim_is_finite(u) && pdfsim_is_finite(v))
    {
        // floor() of huge values is exact in float; the parity of their sum decides the cell.
        pdfsim_float cu = floor(u * scale);
        pdfsim_float cv = floor(v * scale);
        pdfsim_float parity = (cu + cv) - 2.0f * floor((cu + cv) * 0.5f);
        if (parity > 0.5f)
        {
            s.base_color = pdfsim_float3(m.checker_albedo_roughness.x, m.checker_albedo_roughness.y, m.checker_albedo_roughness.z);
            s.roughness = pdfsim_clamp_finite(m.checker_albedo_roughness.w, SCENE_MIN_ROUGHNESS, 1.0f);
        }
    }
    return s;
}

// The shading normal with the procedural perturbation: a height field
//   h(u, v) = A / (2 pi f) sin(2 pi f u) sin(2 pi f v)
// (A = amplitude = the largest slope, f = frequency in bumps per metre) applied as a bump map:
// n' = normalize(n - dh/du T - dh/dv B), B = sign * cross(n, T). |grad h| <= A, so the normal tilts
// by at most atan(A) (45 degrees for A = 1). Off (returns n) when A or f is 0.
PDFSIM_FUNC pdfsim_float3 scene_perturbed_normal(SceneMaterial m, pdfsim_float u, pdfsim_float v, pdfsim_float3 n,
                                                 pdfsim_float3 tangent, pdfsim_float bitangent_sign)
{
    pdfsim_float amplitude = pdfsim_clamp_finite(m.specular.z, 0.0f, 1.0f);
    pdfsim_float freq = m.specular.w;
    if (!(amplitude > 0.0f) || !(freq > 0.0f) || !pdfsim_is_finite(freq) || !pdfsim_is_finite(u) || !pdfsim_is_finite(v))
        return n;
    // Reduce the phase first so huge u, v keep a well-defined (if arbitrary) value.
    pdfsim_float pu = PDFSIM_TWO_PI * pdfsim_fract(u * freq);
    pdfsim_float pv = PDFSIM_TWO_PI * pdfsim_fract(v * freq);
    pdfsim_float dhdu = amplitude * cos(pu) * sin(pv);
    pdfsim_float dhdv = amplitude * sin(pu) * cos(pv);
    pdfsim_float3 t = pdfsim_safe_normalize(tangent - n * dot(n, tangent), pdfsim_float3(0.0f, 0.0f, 0.0f));
    if (!(dot(t, t) > 0.5f)) return n;  // degenerate tangent: no perturbation
    pdfsim_float3 b = cross(n, t) * (bitangent_sign < 0.0f ? -1.0f : 1.0f);
    return pdfsim_safe_normalize(n - t * dhdu - b * dhdv, n);
}

#endif  // SCENE_BRDF_H
