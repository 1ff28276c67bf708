// interpolate/shade: perspective-correct barycentrics (the GL formula), then flat,
// Gouraud, Lambert or textured colour, packed to RGBA8. Compiled once per SIMD target
// (see kernels.cpp); every operation is plain IEEE single precision in a fixed order,
// so all targets agree bit for bit.
#if defined(RASTER_SHADE_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef RASTER_SHADE_INL_H_
#undef RASTER_SHADE_INL_H_
#else
#define RASTER_SHADE_INL_H_
#endif

#include <hwy/highway.h>

#include "depth-inl.h"
#include "stages.h"

HWY_BEFORE_NAMESPACE();
namespace raster::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

template <class D>
struct Bary {
  hn::Vec<D> b0, b1, b2; // barycentric coordinates in the submitted triangle
};

// GL's perspective-correct interpolation: b_i = (b_i / w) / (1 / w), both planes
// linear in screen space (one division: w, then two products). The planes are built from each
// vertex's provenance, so a clipped triangle interpolates its source triangle's attributes.
template <class D, class V = hn::Vec<D>>
HWY_INLINE Bary<D> interpolateBary(D d, const TriangleSetup& t, V x, V y) {
  const V w = hn::Div(hn::Set(d, 1.0f), evalPlane(d, t.invW, x, y));
  Bary<D> b;
  b.b1 = hn::Mul(evalPlane(d, t.baryOverW[0], x, y), w);
  b.b2 = hn::Mul(evalPlane(d, t.baryOverW[1], x, y), w);
  b.b0 = hn::Sub(hn::Sub(hn::Set(d, 1.0f), b.b1), b.b2);
  return b;
}

// b_k / w: the barycentrics times the pixel's 1 / w, for what needs only a direction.
template <class D, class V = hn::Vec<D>>
HWY_INLINE Bary<D> weightsOverW(D d, const TriangleSetup& t, V x, V y) {
  Bary<D> b;
  b.b1 = evalPlane(d, t.baryOverW[0], x, y);
  b.b2 = evalPlane(d, t.baryOverW[1], x, y);
  b.b0 = hn::Sub(hn::Sub(evalPlane(d, t.invW, x, y), b.b1), b.b2);
  return b;
}

template <class D, class V = hn::Vec<D>>
HWY_INLINE V mix3(D d, const Bary<D>& b, float a0, float a1, float a2) {
  return hn::Add(hn::Add(hn::Mul(b.b0, hn::Set(d, a0)), hn::Mul(b.b1, hn::Set(d, a1))),
                 hn::Mul(b.b2, hn::Set(d, a2)));
}

template <class D>
struct Rgba {
  hn::Vec<D> r, g, b, a; // 0..255
};

// ambient + (1 - ambient) max(0, n . l), n the normalised interpolated normal.
template <class D, class V = hn::Vec<D>>
HWY_INLINE V lambertFactor(D d, const ShadeInputs& in, const Bary<D>& b) {
  const glm::vec3 n[3] = {in.normals[in.idx[0]], in.normals[in.idx[1]], in.normals[in.idx[2]]};
  const V nx = mix3(d, b, n[0].x, n[1].x, n[2].x);
  const V ny = mix3(d, b, n[0].y, n[1].y, n[2].y);
  const V nz = mix3(d, b, n[0].z, n[1].z, n[2].z);
  const V len2 = hn::Add(hn::Add(hn::Mul(nx, nx), hn::Mul(ny, ny)), hn::Mul(nz, nz));
  const V dot =
      hn::Add(hn::Add(hn::Mul(nx, hn::Set(d, in.light.x)), hn::Mul(ny, hn::Set(d, in.light.y))),
              hn::Mul(nz, hn::Set(d, in.light.z)));
  const auto ok = hn::Gt(len2, hn::Zero(d));
  const V safeLen2 = hn::IfThenElse(ok, len2, hn::Set(d, 1.0f));
  const V cosine = hn::IfThenElseZero(ok, hn::Div(dot, hn::Sqrt(safeLen2)));
  const float ambient = in.state->ambient;
  return hn::Add(hn::Set(d, ambient),
                 hn::Mul(hn::Set(d, 1.0f - ambient), hn::Max(cosine, hn::Zero(d))));
}

// Texel coordinates of one axis at one level: wrapped or clamped integer indices.
template <class DI, class VI = hn::Vec<DI>>
HWY_INLINE VI wrapTexel(DI di, TextureWrap wrap, VI i, VI size) {
  if (wrap == TextureWrap::Repeat)
    return hn::And(i, hn::Sub(size, hn::Set(di, 1))); // sizes are powers of two
  return hn::Min(hn::Max(i, hn::Zero(di)), hn::Sub(size, hn::Set(di, 1)));
}

template <class D, class V = hn::Vec<D>>
HWY_INLINE void unpack(D d, hn::Vec<hn::RebindToUnsigned<D>> texel, V& r, V& g, V& b, V& a) {
  const hn::RebindToUnsigned<D> du;
  const hn::RebindToSigned<D> di;
  const auto byte = hn::Set(du, 0xFFu);
  r = hn::ConvertTo(d, hn::BitCast(di, hn::And(texel, byte)));
  g = hn::ConvertTo(d, hn::BitCast(di, hn::And(hn::ShiftRight<8>(texel), byte)));
  b = hn::ConvertTo(d, hn::BitCast(di, hn::And(hn::ShiftRight<16>(texel), byte)));
  a = hn::ConvertTo(d, hn::BitCast(di, hn::ShiftRight<24>(texel)));
}

// Samples the texture at (u, v): the mip level whose texel footprint is nearest the
// pixel's (GL's *_MIPMAP_NEAREST, chosen by comparing rho^2 with 2^(2k+1), exactly),
// then nearest or bilinear inside it. The footprint rho comes from the analytic
// derivatives of the perspective-correct (u, v).
template <class D, class V = hn::Vec<D>>
HWY_INLINE Rgba<D> sampleTexture(D d, const TriangleSetup& t, const ShadeInputs& in,
                                 const Bary<D>& b, V x, V y) {
  const hn::RebindToSigned<D> di;
  const hn::RebindToUnsigned<D> du;
  using VI = hn::Vec<decltype(di)>;
  const Texture& tex = *in.state->texture;
  const glm::vec2 uv[3] = {in.uvs[in.idx[0]], in.uvs[in.idx[1]], in.uvs[in.idx[2]]};
  const V u = mix3(d, b, uv[0].x, uv[1].x, uv[2].x);
  const V v = mix3(d, b, uv[0].y, uv[1].y, uv[2].y);

  VI level = hn::Zero(di);
  const int levels = tex.mipmapped ? static_cast<int>(tex.levels.size()) : 1;
  if (levels > 1) {
    // d(b_k)/dx = (p_k,x (1/w) - (b_k/w) (1/w)_x) / (1/w)^2, and so on.
    const V oneOverW = evalPlane(d, t.invW, x, y);
    const V q1 = evalPlane(d, t.baryOverW[0], x, y), q2 = evalPlane(d, t.baryOverW[1], x, y);
    const V w2 = hn::Mul(oneOverW, oneOverW);
    auto deriv = [&](int axis, V q, const float* plane) {
      return hn::Div(
          hn::Sub(hn::Mul(hn::Set(d, plane[axis]), oneOverW), hn::Mul(q, hn::Set(d, t.invW[axis]))),
          w2);
    };
    const float W0 = static_cast<float>(tex.levels[0].width);
    const float H0 = static_cast<float>(tex.levels[0].height);
    V rho2 = hn::Zero(d);
    for (int axis = 0; axis < 2; ++axis) {
      const V db1 = deriv(axis, q1, t.baryOverW[0]), db2 = deriv(axis, q2, t.baryOverW[1]);
      const V dsu = hn::Mul(hn::Add(hn::Mul(db1, hn::Set(d, uv[1].x - uv[0].x)),
                                    hn::Mul(db2, hn::Set(d, uv[2].x - uv[0].x))),
                            hn::Set(d, W0));
      const V dsv = hn::Mul(hn::Add(hn::Mul(db1, hn::Set(d, uv[1].y - uv[0].y)),
                                    hn::Mul(db2, hn::Set(d, uv[2].y - uv[0].y))),
                            hn::Set(d, H0));
      rho2 = hn::Max(rho2, hn::Add(hn::Mul(dsu, dsu), hn::Mul(dsv, dsv)));
    }
    for (int k = 0; k + 1 < levels; ++k) {
      const float threshold = static_cast<float>(1u << (2 * k + 1)); // 2^(2k+1)
      level =
          hn::Add(level, hn::IfThenElseZero(hn::RebindMask(di, hn::Gt(rho2, hn::Set(d, threshold))),
                                            hn::Set(di, 1)));
    }
  }
  const VI W = hn::Max(hn::Set(di, tex.levels[0].width) >> level, hn::Set(di, 1));
  const VI H = hn::Max(hn::Set(di, tex.levels[0].height) >> level, hn::Set(di, 1));
  const VI base = hn::GatherIndex(di, tex.levelOffsets.data(), level);
  const V Wf = hn::ConvertTo(d, W), Hf = hn::ConvertTo(d, H);
  const V limit = hn::Set(d, 8388608.0f); // 2^23: keeps the conversions in range
  auto clampCoord = [&](V s) { return hn::Min(hn::Max(s, hn::Neg(limit)), limit); };
  const TextureWrap wrap = tex.wrap;
  const uint32_t* texels = tex.packed.data();
  Rgba<D> c;
  if (tex.filter == TextureFilter::Nearest) {
    const VI ix = wrapTexel(di, wrap, hn::ConvertTo(di, hn::Floor(clampCoord(hn::Mul(u, Wf)))), W);
    const VI iy = wrapTexel(di, wrap, hn::ConvertTo(di, hn::Floor(clampCoord(hn::Mul(v, Hf)))), H);
    const auto texel = hn::GatherIndex(du, texels, hn::Add(base, hn::Add(hn::Mul(iy, W), ix)));
    unpack(d, texel, c.r, c.g, c.b, c.a);
    return c;
  }
  const V half = hn::Set(d, 0.5f);
  const V su = clampCoord(hn::Sub(hn::Mul(u, Wf), half));
  const V sv = clampCoord(hn::Sub(hn::Mul(v, Hf), half));
  const V fu0 = hn::Floor(su), fv0 = hn::Floor(sv);
  const V fx = hn::Sub(su, fu0), fy = hn::Sub(sv, fv0);
  const VI x0 = hn::ConvertTo(di, fu0), y0 = hn::ConvertTo(di, fv0);
  const VI one = hn::Set(di, 1);
  const VI xa = wrapTexel(di, wrap, x0, W), xb = wrapTexel(di, wrap, hn::Add(x0, one), W);
  const VI ya = hn::Mul(wrapTexel(di, wrap, y0, H), W),
           yb = hn::Mul(wrapTexel(di, wrap, hn::Add(y0, one), H), W);
  V r[4], g[4], bl[4], a[4];
  const VI idx[4] = {hn::Add(base, hn::Add(ya, xa)), hn::Add(base, hn::Add(ya, xb)),
                     hn::Add(base, hn::Add(yb, xa)), hn::Add(base, hn::Add(yb, xb))};
  for (int k = 0; k < 4; ++k)
    unpack(d, hn::GatherIndex(du, texels, idx[k]), r[k], g[k], bl[k], a[k]);
  const V one_f = hn::Set(d, 1.0f);
  const V gx = hn::Sub(one_f, fx), gy = hn::Sub(one_f, fy);
  auto blend = [&](const V* ch) {
    const V bottom = hn::Add(hn::Mul(ch[0], gx), hn::Mul(ch[1], fx));
    const V top = hn::Add(hn::Mul(ch[2], gx), hn::Mul(ch[3], fx));
    return hn::Add(hn::Mul(bottom, gy), hn::Mul(top, fy));
  };
  c.r = blend(r);
  c.g = blend(g);
  c.b = blend(bl);
  c.a = blend(a);
  return c;
}

// One channel in 0..255 (clamped) to its byte, rounding to nearest: floor(x + 0.5). On x86 the
// sum (0.5 to 255.5) is converted by truncation, which is floor for it, in one instruction
// (Highway's ConvertTo adds a fix-up for values beyond int32 that never come here: four operations
// on AVX-512); elsewhere floor's integer f is turned into bits by adding 2^23, which is exact and
// leaves f in the low mantissa bits. The same bits either way.
template <class D, class V = hn::Vec<D>>
HWY_INLINE hn::Vec<hn::RebindToUnsigned<D>> channelByte(D d, V x) {
  const hn::RebindToUnsigned<D> du;
  const V clamped = hn::Min(hn::Max(x, hn::Zero(d)), hn::Set(d, 255.0f)); // never NaN
  const V sum = hn::Add(clamped, hn::Set(d, 0.5f));
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX2 || HWY_TARGET == HWY_SSE4
  constexpr size_t kBytes = sizeof(hn::TFromD<D>) * hn::MaxLanes(d);
#if HWY_TARGET == HWY_AVX3
  if constexpr (kBytes == 64)
    return hn::Vec<decltype(du)>{_mm512_cvttps_epi32(sum.raw)};
#endif
#if HWY_TARGET != HWY_SSE4
  if constexpr (kBytes == 32)
    return hn::Vec<decltype(du)>{_mm256_cvttps_epi32(sum.raw)};
#endif
  if constexpr (kBytes == 16)
    return hn::Vec<decltype(du)>{_mm_cvttps_epi32(sum.raw)};
#endif
  return hn::And(hn::BitCast(du, hn::Add(hn::Floor(sum), hn::Set(d, 8388608.0f))),
                 hn::Set(du, 0x1FFu));
}

// RGBA in 0..255 to packed RGBA8, each channel rounded to nearest.
template <class D>
HWY_INLINE hn::Vec<hn::RebindToUnsigned<D>> packColor(D d, const Rgba<D>& c) {
  return hn::Or(
      hn::Or(channelByte(d, c.r), hn::ShiftLeft<8>(channelByte(d, c.g))),
      hn::Or(hn::ShiftLeft<16>(channelByte(d, c.b)), hn::ShiftLeft<24>(channelByte(d, c.a))));
}

// The colour of the lanes' pixels, packed (kCommon: see Modes).
template <bool kCommon, class D, class V = hn::Vec<D>>
HWY_INLINE hn::Vec<hn::RebindToUnsigned<D>> shadePixels(D d, const TriangleSetup& t,
                                                        const ShadeInputs& in, V x, V y) {
  const DrawState& s = *in.state;
  const Modes<kCommon> m{s, in};
  const V k255 = hn::Set(d, 255.0f);
  Rgba<D> c;
  if (m.shading() == Shading::Flat) {
    c.r = hn::Set(d, s.color.r * 255.0f);
    c.g = hn::Set(d, s.color.g * 255.0f);
    c.b = hn::Set(d, s.color.b * 255.0f);
    c.a = hn::Set(d, s.color.a * 255.0f);
    return packColor(d, c);
  }
  // Lambert with the draw's colour reads the weights only for the normal, whose direction alone
  // counts: b_k / w serve, their common factor w cancelling (no division by 1 / w).
  const bool directionOnly = m.shading() == Shading::Lambert && !m.hasColors() && m.hasNormals();
  const Bary<D> b = directionOnly ? weightsOverW(d, t, x, y) : interpolateBary(d, t, x, y);
  if (m.shading() == Shading::Textured) {
    c = sampleTexture(d, t, in, b, x, y);
    c.r = hn::Mul(c.r, hn::Set(d, s.color.r));
    c.g = hn::Mul(c.g, hn::Set(d, s.color.g));
    c.b = hn::Mul(c.b, hn::Set(d, s.color.b));
    c.a = hn::Mul(c.a, hn::Set(d, s.color.a));
  } else if (!m.hasColors()) { // the draw's colour, exactly
    c.r = hn::Set(d, s.color.r * 255.0f);
    c.g = hn::Set(d, s.color.g * 255.0f);
    c.b = hn::Set(d, s.color.b * 255.0f);
    c.a = hn::Set(d, s.color.a * 255.0f);
  } else {
    const glm::vec4 &c0 = in.colors[in.idx[0]], &c1 = in.colors[in.idx[1]],
                    &c2 = in.colors[in.idx[2]];
    c.r = hn::Mul(mix3(d, b, c0.r, c1.r, c2.r), k255);
    c.g = hn::Mul(mix3(d, b, c0.g, c1.g, c2.g), k255);
    c.b = hn::Mul(mix3(d, b, c0.b, c1.b, c2.b), k255);
    c.a = hn::Mul(mix3(d, b, c0.a, c1.a, c2.a), k255);
  }
  if ((m.shading() == Shading::Lambert || m.shading() == Shading::Textured) && m.hasNormals()) {
    const V f = lambertFactor(d, in, b);
    c.r = hn::Mul(c.r, f);
    c.g = hn::Mul(c.g, f);
    c.b = hn::Mul(c.b, f);
  }
  return packColor(d, c);
}

// The fragments' packed colours blended over the pixels' (DrawState::blend, not None): in
// single precision, in this order, then rounded as packColor does.
template <class D, class VU = hn::Vec<hn::RebindToUnsigned<D>>>
HWY_INLINE VU blendPixels(D d, Blend blend, VU src, VU dst) {
  using V = hn::Vec<D>;
  Rgba<D> s, t;
  unpack(d, src, s.r, s.g, s.b, s.a);
  unpack(d, dst, t.r, t.g, t.b, t.a);
  const V a = hn::Div(s.a, hn::Set(d, 255.0f));
  const V keep = blend == Blend::Alpha ? hn::Sub(hn::Set(d, 1.0f), a) : hn::Set(d, 1.0f);
  Rgba<D> o;
  o.r = hn::Add(hn::Mul(s.r, a), hn::Mul(t.r, keep));
  o.g = hn::Add(hn::Mul(s.g, a), hn::Mul(t.g, keep));
  o.b = hn::Add(hn::Mul(s.b, a), hn::Mul(t.b, keep));
  o.a = hn::Add(hn::Mul(s.a, a), hn::Mul(t.a, keep));
  return packColor(d, o);
}

} // namespace raster::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif
