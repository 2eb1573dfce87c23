/* force_lanes.h: the Hertz–Mindlin contacts of force.c W at a time in SIMD lanes, included once
 * per instruction set (force.c: SSE2 with W = 2, AVX2 with W = 4, AVX-512F with W = 8), each
 * instance compiled for its set by a target attribute and chosen at run time (dem_ctx_set_simd).
 *
 * Every lane performs exactly the operations of eval_scalar + dem_hm_eval_coef in the same order
 * (IEEE packed arithmetic is bitwise the scalar one; no fused multiply-add: the C11 build keeps
 * -ffp-contract=off and no instance asks for FMA), and the law's branches become per-lane
 * selections, taken when some lane needs them. So a contact gets the same bits whichever
 * instance evaluates it and in which lane. Energies, forces and torques are then added in
 * contact order, lane 0 first, as the scalar loop adds them; the contacts left over (fewer than
 * W) go to the scalar loop. Test: dem.simd_kernels_match_scalar_bitwise.
 *
 * The includer defines: W, SFX (name suffix), TGT (the target attribute), VT and MT (vector and
 * mask types), and the operations VSET1 VZERO VSETR(...) VLOADU VSTOREU VADD VSUB VMUL VDIV VSQRT
 * VNEG (sign flip), VLT VGT VNEQ (-> MT), VSEL(m, a, b) (m ? a : b), MAND, MANDNOT (~a & b),
 * MANY (some lane set), MBITS(bits) (lane l = bit l), and LANES(X, a, b) = X(0, a, b), ...,
 * X(W - 1, a, b). The end of this file undefines them all, ready for the next instance. */

#define CAT_(a, b) a##_##b
#define CAT(a, b) CAT_(a, b)

/* `uni`: every contact of the call has the material pair b->cf_one (a compile-time constant
 * in the two instances below), so its constants are broadcast once instead of gathered per
 * contact from W coefficient records: the pass is bound by such scattered loads. */
static inline TGT __attribute__((always_inline)) double
CAT(eval_lanes_body, SFX)(const block_ctx *b, const contact_chunk *restrict c, int m,
                          const int uni)
{
    const dem_store *s = b->s;
    const double *restrict vx = s->vx, *restrict vy = s->vy, *restrict vz = s->vz;
    const double *restrict wx = s->wx, *restrict wy = s->wy, *restrict wz = s->wz;
    const double *restrict r = s->r, *restrict inv_m = s->inv_m;
    const int *restrict mat = s->mat;
    double *fx = s->fx, *fy = s->fy, *fz = s->fz, *tx = s->tx, *ty = s->ty, *tz = s->tz;
    double *restrict hist = b->nl->hist;
    unsigned char *restrict touch = b->nl->touch;
    const VT dt = VSET1(b->dt), zero = VZERO(), one = VSET1(1.0);
    const VT half = VSET1(0.5), two3 = VSET1(2.0 / 3.0);
    const dem_hm_coef *co = uni ? &b->cf_one->hm : &b->coef->hm;
    const VT kn1 = VSET1(co->kn), cn1 = VSET1(co->cn), kt1 = VSET1(co->kt);
    const VT ct1 = VSET1(co->ct), mu_s1 = VSET1(co->mu_s), mu_r1 = VSET1(co->mu_r);
    const MT cdt1 = MBITS(co->roll == &dem_rolling_cdt ? (1u << W) - 1 : 0u);
    double diss = 0.0;
    int k = 0;
    for (; k + W <= m; k += W) {
        size_t iv[W], jv[W];
        const dem_hm_coef *cf[W];
        double *hp[W];
        unsigned cdtb = 0;
        for (int l = 0; l < W; l++) {
            iv[l] = (size_t)c->i[k + l], jv[l] = (size_t)c->j[k + l];
            cf[l] = uni ? co : &b->coef[mat[iv[l]] * b->nmat + mat[jv[l]]].hm;
            hp[l] = hist + c->e[k + l] * DEM_HIST + DEM_H_XI;
            cdtb |= (unsigned)(cf[l]->roll == &dem_rolling_cdt) << l;
            touch[c->e[k + l]] = 1;
        }
/* lane gathers: a[ix[l]], the spring component q of each lane's history, the pairs' constant f */
#define GI_(l, a, ix) a[ix[l]]
#define GI(a, ix) VSETR(LANES(GI_, a, ix))
#define GH_(l, q, u_) hp[l][q]
#define GH(q) VSETR(LANES(GH_, q, 0))
#define CF_(l, f, u_) cf[l]->f
#define CFW(f) (uni ? f##1 : VSETR(LANES(CF_, f, 0)))
        /* geometry (eval_scalar) */
        const VT ri = GI(r, iv), rj = GI(r, jv), rs = VADD(ri, rj);
        const VT d = VSQRT(VLOADU(c->d2 + k)), inv_d = VDIV(one, d);
        const VT n0 = VMUL(VLOADU(c->dx + k), inv_d);
        const VT n1 = VMUL(VLOADU(c->dy + k), inv_d);
        const VT n2 = VMUL(VLOADU(c->dz + k), inv_d);
        const VT delta = VSUB(rs, d);
        const VT sim = VADD(GI(inv_m, iv), GI(inv_m, jv));
        const VT q = VDIV(one, VMUL(rs, sim));
        const VT Rst = VMUL(VMUL(VMUL(ri, rj), sim), q);
        const VT mst = VMUL(rs, q);
        const VT li = VSUB(ri, VMUL(half, delta)), lj = VSUB(rj, VMUL(half, delta));
        const VT wi0 = GI(wx, iv), wi1 = GI(wy, iv), wi2 = GI(wz, iv);
        const VT wj0 = GI(wx, jv), wj1 = GI(wy, jv), wj2 = GI(wz, jv);
        const VT vr0 = VADD(VADD(VSUB(GI(vx, iv), GI(vx, jv)),
                                 VMUL(li, VSUB(VMUL(wi1, n2), VMUL(wi2, n1)))),
                            VMUL(lj, VSUB(VMUL(wj1, n2), VMUL(wj2, n1))));
        const VT vr1 = VADD(VADD(VSUB(GI(vy, iv), GI(vy, jv)),
                                 VMUL(li, VSUB(VMUL(wi2, n0), VMUL(wi0, n2)))),
                            VMUL(lj, VSUB(VMUL(wj2, n0), VMUL(wj0, n2))));
        const VT vr2 = VADD(VADD(VSUB(GI(vz, iv), GI(vz, jv)),
                                 VMUL(li, VSUB(VMUL(wi0, n1), VMUL(wi1, n0)))),
                            VMUL(lj, VSUB(VMUL(wj0, n1), VMUL(wj1, n0))));
        const VT w0 = VSUB(wi0, wj0), w1 = VSUB(wi1, wj1), w2 = VSUB(wi2, wj2);
        /* the law (dem_hm_eval_coef) */
        const VT sRd = VSQRT(VMUL(Rst, delta));
        const VT sq = VSQRT(VMUL(mst, sRd));
        const VT vn = VADD(VADD(VMUL(vr0, n0), VMUL(vr1, n1)), VMUL(vr2, n2));
        const VT vt0 = VSUB(vr0, VMUL(vn, n0)), vt1 = VSUB(vr1, VMUL(vn, n1));
        const VT vt2 = VSUB(vr2, VMUL(vn, n2));
        const VT Sn = VMUL(CFW(kn), sRd);
        const VT gn = VMUL(CFW(cn), sq);
        const VT fe = VMUL(VMUL(two3, Sn), delta);
        VT fn = VADD(fe, VMUL(gn, vn));
        fn = VSEL(VLT(fn, zero), zero, fn);
        VT P = VMUL(VSUB(fn, fe), vn);
        VT x0 = GH(0), x1 = GH(1), x2 = GH(2);
        const VT xn = VADD(VADD(VMUL(x0, n0), VMUL(x1, n1)), VMUL(x2, n2));
        const MT rot = VNEQ(xn, zero);
        if (MANY(rot)) {
            const VT l0 = VADD(VADD(VMUL(x0, x0), VMUL(x1, x1)), VMUL(x2, x2));
            const VT p0 = VSUB(x0, VMUL(xn, n0)), p1 = VSUB(x1, VMUL(xn, n1));
            const VT p2 = VSUB(x2, VMUL(xn, n2));
            const VT xn2 = VMUL(xn, xn);
            const MT ser = VLT(xn2, VMUL(VSET1(1e-5), l0));
            const VT rho = VDIV(xn2, l0);
            VT qr = VADD(one, VMUL(rho, VADD(half, VMUL(rho, VADD(VSET1(0.375),
                                                               VMUL(rho, VSET1(0.3125)))))));
            if (MANY(MANDNOT(ser, rot))) {
                const VT l1 = VADD(VADD(VMUL(p0, p0), VMUL(p1, p1)), VMUL(p2, p2));
                const VT qe = VSEL(VGT(l1, zero), VSQRT(VDIV(l0, l1)), one);
                qr = VSEL(ser, qr, qe);
            }
            x0 = VSEL(rot, VMUL(p0, qr), x0);
            x1 = VSEL(rot, VMUL(p1, qr), x1);
            x2 = VSEL(rot, VMUL(p2, qr), x2);
        }
        x0 = VADD(x0, VMUL(vt0, dt));
        x1 = VADD(x1, VMUL(vt1, dt));
        x2 = VADD(x2, VMUL(vt2, dt));
        const VT St = VMUL(CFW(kt), sRd);
        const VT gt = VMUL(CFW(ct), sq);
        const VT nSt = VNEG(St);
        VT ft0 = VSUB(VMUL(nSt, x0), VMUL(gt, vt0));
        VT ft1 = VSUB(VMUL(nSt, x1), VMUL(gt, vt1));
        VT ft2 = VSUB(VMUL(nSt, x2), VMUL(gt, vt2));
        const VT ftt = VADD(VADD(VMUL(ft0, ft0), VMUL(ft1, ft1)), VMUL(ft2, ft2));
        const VT fmax = VMUL(CFW(mu_s), fn);
        const MT sl = VGT(ftt, VMUL(fmax, fmax));
        const VT Pst = VADD(P, VMUL(gt, VADD(VADD(VMUL(vt0, vt0), VMUL(vt1, vt1)),
                                             VMUL(vt2, vt2))));
        if (MANY(sl)) {
            const VT qs = VDIV(fmax, VSQRT(ftt));
            const VT iSt = VDIV(one, St);
            const VT s0 = VMUL(ft0, qs), s1 = VMUL(ft1, qs), s2 = VMUL(ft2, qs);
            /* the spring carries the Coulomb force alone: xi = -F_t / S_t (hertz_mindlin.h) */
            const VT y0 = VMUL(VNEG(s0), iSt), y1 = VMUL(VNEG(s1), iSt);
            const VT y2 = VMUL(VNEG(s2), iSt);
            const VT Psl = VSUB(P, VADD(VADD(VMUL(s0, vt0), VMUL(s1, vt1)), VMUL(s2, vt2)));
            ft0 = VSEL(sl, s0, ft0);
            ft1 = VSEL(sl, s1, ft1);
            ft2 = VSEL(sl, s2, ft2);
            x0 = VSEL(sl, y0, x0);
            x1 = VSEL(sl, y1, x1);
            x2 = VSEL(sl, y2, x2);
            P = VSEL(sl, Psl, Pst);
        } else {
            P = Pst;
        }
        double hx[3][W];
        VSTOREU(hx[0], x0), VSTOREU(hx[1], x1), VSTOREU(hx[2], x2);
        for (int l = 0; l < W; l++) hp[l][0] = hx[0][l], hp[l][1] = hx[1][l], hp[l][2] = hx[2][l];
        const VT nfn = VNEG(fn);
        const VT F0 = VADD(VMUL(nfn, n0), ft0), F1 = VADD(VMUL(nfn, n1), ft1);
        const VT F2 = VADD(VMUL(nfn, n2), ft2);
        const VT c0 = VSUB(VMUL(n1, ft2), VMUL(n2, ft1));
        const VT c1 = VSUB(VMUL(n2, ft0), VMUL(n0, ft2));
        const VT c2 = VSUB(VMUL(n0, ft1), VMUL(n1, ft0));
        VT ti0 = VMUL(li, c0), ti1 = VMUL(li, c1), ti2 = VMUL(li, c2);
        VT tj0 = VMUL(lj, c0), tj1 = VMUL(lj, c1), tj2 = VMUL(lj, c2);
        /* rolling, cdt: lanes with rolling on and w_rel != 0 */
        const VT ww = VADD(VADD(VMUL(w0, w0), VMUL(w1, w1)), VMUL(w2, w2));
        const MT on = MAND(uni ? cdt1 : MBITS(cdtb), VGT(ww, zero));
        if (MANY(on)) {
            const VT f = VDIV(VMUL(CFW(mu_r), fn), VSQRT(ww));
            const VT ci = VMUL(f, ri), cj = VMUL(f, rj);
            ti0 = VSEL(on, VSUB(ti0, VMUL(ci, w0)), ti0);
            ti1 = VSEL(on, VSUB(ti1, VMUL(ci, w1)), ti1);
            ti2 = VSEL(on, VSUB(ti2, VMUL(ci, w2)), ti2);
            tj0 = VSEL(on, VADD(tj0, VMUL(cj, w0)), tj0);
            tj1 = VSEL(on, VADD(tj1, VMUL(cj, w1)), tj1);
            tj2 = VSEL(on, VADD(tj2, VMUL(cj, w2)), tj2);
            P = VSEL(on, VADD(P, VMUL(VADD(ci, cj), ww)), P);
        }
        /* accumulate in contact order: lane 0 first */
        double Pl[W], Fl[3][W], Til[3][W], Tjl[3][W];
        VSTOREU(Pl, VMUL(P, dt));
        VSTOREU(Fl[0], F0), VSTOREU(Fl[1], F1), VSTOREU(Fl[2], F2);
        VSTOREU(Til[0], ti0), VSTOREU(Til[1], ti1), VSTOREU(Til[2], ti2);
        VSTOREU(Tjl[0], tj0), VSTOREU(Tjl[1], tj1), VSTOREU(Tjl[2], tj2);
        for (int l = 0; l < W; l++) diss += Pl[l];
        for (int l = 0; l < W; l++) {
            const double Fa[3] = {Fl[0][l], Fl[1][l], Fl[2][l]};
            const double Ta[3] = {Til[0][l], Til[1][l], Til[2][l]};
            const double Tb[3] = {Tjl[0][l], Tjl[1][l], Tjl[2][l]};
            add_ft(b, fx, fy, fz, tx, ty, tz, iv[l], 1.0, Fa, Ta);
            add_ft(b, fx, fy, fz, tx, ty, tz, jv[l], -1.0, Fa, Tb);
        }
#undef CFW
#undef CF_
#undef GH
#undef GH_
#undef GI
#undef GI_
    }
    return diss + eval_scalar(b, c, k, m); /* the contacts left over */
}

static TGT double CAT(eval_lanes_one, SFX)(const block_ctx *b, const contact_chunk *restrict c,
                                           int m)
{
    return CAT(eval_lanes_body, SFX)(b, c, m, 1);
}

static TGT double CAT(eval_lanes, SFX)(const block_ctx *b, const contact_chunk *restrict c, int m)
{
    return CAT(eval_lanes_body, SFX)(b, c, m, 0);
}

#undef CAT
#undef CAT_
#undef W
#undef SFX
#undef TGT
#undef VT
#undef MT
#undef VSET1
#undef VZERO
#undef VSETR
#undef VLOADU
#undef VSTOREU
#undef VADD
#undef VSUB
#undef VMUL
#undef VDIV
#undef VSQRT
#undef VNEG
#undef VLT
#undef VGT
#undef VNEQ
#undef VSEL
#undef MAND
#undef MANDNOT
#undef MANY
#undef MBITS
#undef LANES
