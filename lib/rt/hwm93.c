/* HWM93 horizontal wind (Hedin et al. 1996; see umbra/hwm93.h).
 *
 * Every parameter set (exosphere, thermospheric node, lower-atmosphere node)
 * is a B (divergent) plus a C (rotational) vector spherical-harmonic field.
 * A term of coefficient a, latitude functions bt = BT(n,m), bp = BP(n,m)
 * (Hedin's VSPHR1: bt = [(n-m+1) P(n+1,m) - (n+1) cos(th) P(n,m)] /
 * [sqrt(n(n+1)) sin(th)], bp = m P(n,m) / [sqrt(n(n+1)) sin(th)], th the
 * colatitude, P unnormalised without the Condon-Shortley phase) and a time
 * function T(phi) of a phase phi (local time, longitude, UT, ...) with
 * derivative T' contributes, times its modulation factors g:
 *     B:  u_theta += a g bt T     u_phi += a g bp T'
 *     C:  u_theta += a g bp T'    u_phi -= a g bt T
 * and the wind is meridional = -u_theta (northward), zonal = u_phi.  The
 * tables below list, per parameter family, which coefficient multiplies
 * which (n, m), time function and modulation: that is the model's definition
 * (GLBW5E/GLBW5M/GLBW5S of Hedin's release, coefficient numbers as in his
 * 1-based arrays); the evaluator itself is this file's own.
 *
 * Modulations: annual/semiannual cos(h DR (day - p_k)), F10.7 factors
 * 1 + p_k DFC (DFC = F107A - 150 + PB20 (F107 - F107A)), latitude asymmetry
 * 1 + p_k sin(lat), and the daily-Ap function
 * APDF = APD + (PB45 - 1)(APD + (exp(-PB44 APD) - 1)/PB44), APD = Ap - 4.
 * The model's own angle constants (DGTR = 0.017453 rad/deg, ...) are used as
 * read from the data file: the coefficients were fitted with them.
 *
 * Vertical profile (GWS5/WPROF): above ZL = 200 km
 *     W = Winf + (W0 - Winf) e^-x + (W0 - Winf + W0') x e^-x,  x = S (z - ZL)
 * with W0 = node(200 km) + PWBL(1) Winf and W0' = dnode(200 km) + PWBLD(1)
 * Winf; 100..200 km a cubic spline through the nodes 200, 150, 130, 115,
 * 100 km with the end derivatives S W0' and the 100 km derivative node;
 * below 100 km a spline through the lower nodes around the altitude (3 on
 * each side, natural at the ends, clamped to the 100 km derivative when the
 * 100 km node is among them) -- the model's own local-node scheme. */
#include "umbra/hwm93.h"

#include <math.h>
#include <stddef.h>

enum { NDEG = 13, NORD = 4 };   /* degrees 0..12, orders 0..3 */

enum { FB = 0, FC = 1 };        /* field */
enum { T1 = 0, TC, TS };        /* time function: 1, cos, sin */

enum {                           /* phases */
	P0 = 0, LT1, LT2, LT3, LON1, LON2,
	UT72,    /* SR (ut - p72)                   (exosphere) */
	UTL80,   /* SR (ut - p80) + 2 DGTR lon      (exosphere) */
	LON64,   /* DGTR (lon - p64)                (exosphere, Ap) */
	UT76,    /* SR (ut - p76)                   (exosphere, Ap) */
	LT125,   /* HR (stl - p125)                 (nodes, Ap) */
	NPH
};

enum {                           /* modulation factors */
	G1 = 0,
	CD14, CD18, CD19,            /* seasons from the B coefficients 14, 18, 19 */
	CD14C, CD18C, CD25, CD26, CD32C, CD39C, CD64C, CD87C,
	F1, F5, F7, F75, F8, F11, F12,  /* F10.7 factors of the term's own field */
	ASY1, ASY2,                  /* latitude asymmetry of the term's own field */
	APDF,
	NMOD
};

enum { TAG0 = 0, TDIU, TLNG, TUT, NTAG };   /* C groups reused by the exosphere's Ap cross terms */

struct term {
	unsigned char f, tr, ph, g1, g2, tag, n, m;
	unsigned short k;     /* coefficient number, 1-based */
};

/* One table row: field, time function, phase, two modulations, tag,
 * coefficient k, Hedin's latitude-function indices (l, mo) = (n+1, m+1). */
#define T(f, tr, ph, g1, g2, tag, k, l, mo) { f, tr, ph, g1, g2, tag, (l) - 1, (mo) - 1, k }

/* GLBW5E: exospheric wind WINF. */
static const struct term exo_terms[] = {
	/* time independent */
	T(FB, T1, P0, F1, G1, 0, 2, 3, 1), T(FB, T1, P0, F1, G1, 0, 3, 5, 1), T(FB, T1, P0, F1, G1, 0, 23, 7, 1),
	T(FC, T1, P0, F1, G1, 0, 2, 2, 1), T(FC, T1, P0, F1, G1, 0, 3, 4, 1), T(FC, T1, P0, F1, G1, 0, 23, 6, 1),
	T(FC, T1, P0, F1, G1, 0, 27, 3, 1), T(FC, T1, P0, F1, G1, 0, 15, 5, 1), T(FC, T1, P0, F1, G1, 0, 60, 7, 1),
	T(FC, T1, P0, F1, G1, 0, 161, 9, 1), T(FC, T1, P0, F1, G1, 0, 162, 11, 1), T(FC, T1, P0, F1, G1, 0, 163, 13, 1),
	/* symmetrical semiannual */
	T(FB, T1, P0, CD18, G1, 0, 17, 3, 1), T(FB, T1, P0, CD18, G1, 0, 31, 5, 1),
	T(FC, T1, P0, CD18, G1, 0, 17, 2, 1), T(FC, T1, P0, CD18, G1, 0, 31, 4, 1),
	/* asymmetrical annual */
	T(FB, T1, P0, CD14, F5, 0, 10, 2, 1), T(FB, T1, P0, CD14, F5, 0, 11, 4, 1),
	T(FC, T1, P0, CD14, F5, 0, 10, 3, 1), T(FC, T1, P0, CD14, F5, 0, 11, 5, 1),
	/* diurnal */
	T(FB, TS, LT1, F7, G1, 0, 7, 2, 2), T(FB, TS, LT1, F7, G1, 0, 8, 4, 2), T(FB, TS, LT1, F7, G1, 0, 29, 6, 2),
	T(FB, TS, LT1, F7, G1, 0, 142, 8, 2), T(FB, TS, LT1, F7, G1, 0, 144, 10, 2),
	T(FB, TS, LT1, F7, G1, 0, 182, 3, 2), T(FB, TS, LT1, F7, G1, 0, 184, 5, 2),
	T(FB, TS, LT1, CD14, F75, 0, 13, 3, 2), T(FB, TS, LT1, CD14, F75, 0, 146, 5, 2),
	T(FB, TS, LT1, CD18, F75, 0, 171, 2, 2), T(FB, TS, LT1, CD18, F75, 0, 173, 4, 2),
	T(FB, TC, LT1, F7, G1, 0, 4, 2, 2), T(FB, TC, LT1, F7, G1, 0, 5, 4, 2), T(FB, TC, LT1, F7, G1, 0, 28, 6, 2),
	T(FB, TC, LT1, F7, G1, 0, 141, 8, 2), T(FB, TC, LT1, F7, G1, 0, 143, 10, 2),
	T(FB, TC, LT1, F7, G1, 0, 181, 3, 2), T(FB, TC, LT1, F7, G1, 0, 183, 5, 2),
	T(FB, TC, LT1, CD14, F75, 0, 12, 3, 2), T(FB, TC, LT1, CD14, F75, 0, 145, 5, 2),
	T(FB, TC, LT1, CD18, F75, 0, 170, 2, 2), T(FB, TC, LT1, CD18, F75, 0, 172, 4, 2),
	T(FC, TS, LT1, F7, G1, TDIU, 7, 3, 2), T(FC, TS, LT1, F7, G1, TDIU, 8, 5, 2),
	T(FC, TS, LT1, F7, G1, TDIU, 29, 7, 2), T(FC, TS, LT1, F7, G1, TDIU, 142, 9, 2),
	T(FC, TS, LT1, F7, G1, TDIU, 144, 11, 2), T(FC, TS, LT1, F7, G1, TDIU, 182, 2, 2),
	T(FC, TS, LT1, F7, G1, TDIU, 184, 4, 2), T(FC, TS, LT1, F7, G1, TDIU, 186, 6, 2),
	T(FC, TS, LT1, F7, G1, TDIU, 188, 8, 2), T(FC, TS, LT1, F7, G1, TDIU, 190, 10, 2),
	T(FC, TS, LT1, CD14, F75, TDIU, 13, 2, 2), T(FC, TS, LT1, CD14, F75, TDIU, 146, 4, 2),
	T(FC, TS, LT1, CD18, F75, TDIU, 171, 3, 2), T(FC, TS, LT1, CD18, F75, TDIU, 173, 5, 2),
	T(FC, TC, LT1, F7, G1, TDIU, 4, 3, 2), T(FC, TC, LT1, F7, G1, TDIU, 5, 5, 2),
	T(FC, TC, LT1, F7, G1, TDIU, 28, 7, 2), T(FC, TC, LT1, F7, G1, TDIU, 141, 9, 2),
	T(FC, TC, LT1, F7, G1, TDIU, 143, 11, 2), T(FC, TC, LT1, F7, G1, TDIU, 181, 2, 2),
	T(FC, TC, LT1, F7, G1, TDIU, 183, 4, 2), T(FC, TC, LT1, F7, G1, TDIU, 185, 6, 2),
	T(FC, TC, LT1, F7, G1, TDIU, 187, 8, 2), T(FC, TC, LT1, F7, G1, TDIU, 189, 10, 2),
	T(FC, TC, LT1, CD14, F75, TDIU, 12, 2, 2), T(FC, TC, LT1, CD14, F75, TDIU, 145, 4, 2),
	T(FC, TC, LT1, CD18, F75, TDIU, 170, 3, 2), T(FC, TC, LT1, CD18, F75, TDIU, 172, 5, 2),
	/* semidiurnal */
	T(FB, TS, LT2, F8, G1, 0, 9, 3, 3), T(FB, TS, LT2, F8, G1, 0, 43, 5, 3), T(FB, TS, LT2, F8, G1, 0, 111, 7, 3),
	T(FB, TS, LT2, F8, G1, 0, 152, 4, 3), T(FB, TS, LT2, F8, G1, 0, 154, 6, 3),
	T(FB, TS, LT2, F8, G1, 0, 156, 8, 3), T(FB, TS, LT2, F8, G1, 0, 158, 10, 3),
	T(FB, TS, LT2, CD14, F8, 0, 34, 4, 3), T(FB, TS, LT2, CD14, F8, 0, 148, 6, 3),
	T(FB, TS, LT2, CD18, F8, 0, 134, 3, 3),
	T(FB, TC, LT2, F8, G1, 0, 6, 3, 3), T(FB, TC, LT2, F8, G1, 0, 42, 5, 3), T(FB, TC, LT2, F8, G1, 0, 110, 7, 3),
	T(FB, TC, LT2, F8, G1, 0, 151, 4, 3), T(FB, TC, LT2, F8, G1, 0, 153, 6, 3),
	T(FB, TC, LT2, F8, G1, 0, 155, 8, 3), T(FB, TC, LT2, F8, G1, 0, 157, 10, 3),
	T(FB, TC, LT2, CD14, F8, 0, 24, 4, 3), T(FB, TC, LT2, CD14, F8, 0, 147, 6, 3),
	T(FB, TC, LT2, CD18, F8, 0, 135, 3, 3),
	T(FC, TS, LT2, F8, G1, 0, 9, 4, 3), T(FC, TS, LT2, F8, G1, 0, 43, 6, 3), T(FC, TS, LT2, F8, G1, 0, 111, 8, 3),
	T(FC, TS, LT2, F8, G1, 0, 152, 3, 3), T(FC, TS, LT2, F8, G1, 0, 154, 5, 3),
	T(FC, TS, LT2, F8, G1, 0, 156, 7, 3), T(FC, TS, LT2, F8, G1, 0, 158, 9, 3),
	T(FC, TS, LT2, CD14, F8, 0, 34, 3, 3), T(FC, TS, LT2, CD14, F8, 0, 148, 5, 3),
	T(FC, TS, LT2, CD18, F8, 0, 134, 4, 3),
	T(FC, TC, LT2, F8, G1, 0, 6, 4, 3), T(FC, TC, LT2, F8, G1, 0, 42, 6, 3), T(FC, TC, LT2, F8, G1, 0, 110, 8, 3),
	T(FC, TC, LT2, F8, G1, 0, 151, 3, 3), T(FC, TC, LT2, F8, G1, 0, 153, 5, 3),
	T(FC, TC, LT2, F8, G1, 0, 155, 7, 3), T(FC, TC, LT2, F8, G1, 0, 157, 9, 3),
	T(FC, TC, LT2, CD14, F8, 0, 24, 3, 3), T(FC, TC, LT2, CD14, F8, 0, 147, 5, 3),
	T(FC, TC, LT2, CD18, F8, 0, 135, 4, 3),
	/* terdiurnal */
	T(FB, TS, LT3, G1, G1, 0, 40, 4, 4), T(FB, TS, LT3, G1, G1, 0, 149, 6, 4), T(FB, TS, LT3, G1, G1, 0, 114, 8, 4),
	T(FB, TS, LT3, CD14, G1, 0, 94, 5, 4), T(FB, TS, LT3, CD14, G1, 0, 47, 7, 4),
	T(FB, TC, LT3, G1, G1, 0, 41, 4, 4), T(FB, TC, LT3, G1, G1, 0, 150, 6, 4), T(FB, TC, LT3, G1, G1, 0, 115, 8, 4),
	T(FB, TC, LT3, CD14, G1, 0, 95, 5, 4), T(FB, TC, LT3, CD14, G1, 0, 49, 7, 4),
	T(FC, TS, LT3, G1, G1, 0, 40, 5, 4), T(FC, TS, LT3, G1, G1, 0, 149, 7, 4), T(FC, TS, LT3, G1, G1, 0, 114, 9, 4),
	T(FC, TS, LT3, CD14, G1, 0, 94, 4, 4), T(FC, TS, LT3, CD14, G1, 0, 47, 6, 4),
	T(FC, TC, LT3, G1, G1, 0, 41, 5, 4), T(FC, TC, LT3, G1, G1, 0, 150, 7, 4), T(FC, TC, LT3, G1, G1, 0, 115, 9, 4),
	T(FC, TC, LT3, CD14, G1, 0, 95, 4, 4), T(FC, TC, LT3, CD14, G1, 0, 49, 6, 4),
	/* daily Ap */
	T(FB, T1, P0, APDF, G1, 0, 46, 3, 1), T(FB, T1, P0, APDF, G1, 0, 35, 5, 1), T(FB, T1, P0, APDF, G1, 0, 33, 7, 1),
	T(FB, TS, LT2, APDF, G1, 0, 175, 3, 3), T(FB, TS, LT2, APDF, G1, 0, 177, 5, 3),
	T(FB, TC, LT2, APDF, G1, 0, 174, 3, 3), T(FB, TC, LT2, APDF, G1, 0, 176, 5, 3),
	T(FC, T1, P0, APDF, G1, 0, 46, 2, 1), T(FC, T1, P0, APDF, G1, 0, 35, 4, 1), T(FC, T1, P0, APDF, G1, 0, 33, 6, 1),
	T(FC, TS, LT2, APDF, G1, 0, 175, 4, 3), T(FC, TS, LT2, APDF, G1, 0, 177, 6, 3),
	T(FC, TC, LT2, APDF, G1, 0, 174, 4, 3), T(FC, TC, LT2, APDF, G1, 0, 176, 6, 3),
	/* longitudinal */
	T(FB, TS, LON1, ASY1, F11, 0, 91, 3, 2), T(FB, TS, LON1, ASY1, F11, 0, 92, 5, 2),
	T(FB, TS, LON1, ASY1, F11, 0, 93, 7, 2),
	T(FB, TC, LON1, ASY1, F11, 0, 65, 3, 2), T(FB, TC, LON1, ASY1, F11, 0, 66, 5, 2),
	T(FB, TC, LON1, ASY1, F11, 0, 67, 7, 2),
	T(FB, TS, LON2, ASY2, F11, 0, 191, 3, 3), T(FB, TS, LON2, ASY2, F11, 0, 193, 5, 3),
	T(FB, TS, LON2, ASY2, F11, 0, 195, 7, 3), T(FB, TS, LON2, ASY2, F11, 0, 197, 9, 3),
	T(FB, TC, LON2, ASY2, F11, 0, 192, 3, 3), T(FB, TC, LON2, ASY2, F11, 0, 194, 5, 3),
	T(FB, TC, LON2, ASY2, F11, 0, 196, 7, 3), T(FB, TC, LON2, ASY2, F11, 0, 198, 9, 3),
	T(FC, TS, LON1, ASY1, F11, TLNG, 91, 2, 2), T(FC, TS, LON1, ASY1, F11, TLNG, 92, 4, 2),
	T(FC, TS, LON1, ASY1, F11, TLNG, 93, 6, 2), T(FC, TS, LON1, ASY1, F11, TLNG, 87, 8, 2),
	T(FC, TS, LON1, ASY1, F11, TLNG, 88, 10, 2),
	T(FC, TC, LON1, ASY1, F11, TLNG, 65, 2, 2), T(FC, TC, LON1, ASY1, F11, TLNG, 66, 4, 2),
	T(FC, TC, LON1, ASY1, F11, TLNG, 67, 6, 2), T(FC, TC, LON1, ASY1, F11, TLNG, 73, 8, 2),
	T(FC, TC, LON1, ASY1, F11, TLNG, 74, 10, 2),
	T(FC, TS, LON2, ASY2, F11, TLNG, 191, 4, 3), T(FC, TS, LON2, ASY2, F11, TLNG, 193, 6, 3),
	T(FC, TS, LON2, ASY2, F11, TLNG, 195, 8, 3), T(FC, TS, LON2, ASY2, F11, TLNG, 197, 10, 3),
	T(FC, TC, LON2, ASY2, F11, TLNG, 192, 4, 3), T(FC, TC, LON2, ASY2, F11, TLNG, 194, 6, 3),
	T(FC, TC, LON2, ASY2, F11, TLNG, 196, 8, 3), T(FC, TC, LON2, ASY2, F11, TLNG, 198, 10, 3),
	/* UT and mixed UT/longitude */
	T(FB, TC, UT72, F12, G1, 0, 69, 2, 1), T(FB, TC, UT72, F12, G1, 0, 70, 4, 1),
	T(FB, TC, UT72, F12, G1, 0, 71, 6, 1), T(FB, TC, UT72, F12, G1, 0, 116, 8, 1),
	T(FB, TC, UT72, F12, G1, 0, 117, 10, 1), T(FB, TC, UT72, F12, G1, 0, 118, 12, 1),
	T(FB, TC, UTL80, F12, G1, 0, 77, 4, 3), T(FB, TC, UTL80, F12, G1, 0, 78, 6, 3),
	T(FB, TC, UTL80, F12, G1, 0, 79, 8, 3),
	T(FC, TC, UT72, F12, G1, TUT, 69, 3, 1), T(FC, TC, UT72, F12, G1, TUT, 70, 5, 1),
	T(FC, TC, UT72, F12, G1, TUT, 71, 7, 1), T(FC, TC, UT72, F12, G1, TUT, 116, 9, 1),
	T(FC, TC, UT72, F12, G1, TUT, 117, 11, 1), T(FC, TC, UT72, F12, G1, TUT, 118, 13, 1),
	T(FC, TS, UTL80, F12, G1, TUT, 77, 3, 3), T(FC, TS, UTL80, F12, G1, TUT, 78, 5, 3),
	T(FC, TS, UTL80, F12, G1, TUT, 79, 7, 3), T(FC, TS, UTL80, F12, G1, TUT, 165, 9, 3),
	T(FC, TS, UTL80, F12, G1, TUT, 166, 11, 3), T(FC, TS, UTL80, F12, G1, TUT, 167, 13, 3),
	/* mixed Ap / UT / longitude (B part; the C part is the cross terms) */
	T(FB, TC, LON64, APDF, G1, 0, 61, 3, 2), T(FB, TC, LON64, APDF, G1, 0, 62, 5, 2),
	T(FB, TC, LON64, APDF, G1, 0, 63, 7, 2),
	T(FB, TC, UT76, APDF, G1, 0, 84, 2, 1), T(FB, TC, UT76, APDF, G1, 0, 85, 4, 1),
	T(FB, TC, UT76, APDF, G1, 0, 86, 6, 1),
};

/* GLBW5M: thermospheric nodes. */
static const struct term node_terms[] = {
	T(FB, T1, P0, G1, G1, 0, 2, 3, 1), T(FB, T1, P0, G1, G1, 0, 3, 5, 1), T(FB, T1, P0, G1, G1, 0, 23, 7, 1),
	T(FC, T1, P0, G1, G1, 0, 2, 2, 1), T(FC, T1, P0, G1, G1, 0, 3, 4, 1), T(FC, T1, P0, G1, G1, 0, 23, 6, 1),
	T(FC, T1, P0, G1, G1, 0, 27, 3, 1), T(FC, T1, P0, G1, G1, 0, 15, 5, 1), T(FC, T1, P0, G1, G1, 0, 60, 7, 1),
	T(FB, T1, P0, CD18, G1, 0, 17, 3, 1), T(FB, T1, P0, CD18, G1, 0, 31, 5, 1),
	T(FC, T1, P0, CD18, G1, 0, 17, 2, 1), T(FC, T1, P0, CD18, G1, 0, 31, 4, 1),
	T(FB, T1, P0, CD14, G1, 0, 10, 2, 1), T(FB, T1, P0, CD14, G1, 0, 11, 4, 1),
	T(FC, T1, P0, CD14, G1, 0, 10, 3, 1), T(FC, T1, P0, CD14, G1, 0, 11, 5, 1),
	/* diurnal */
	T(FB, TS, LT1, G1, G1, 0, 7, 2, 2), T(FB, TS, LT1, G1, G1, 0, 8, 4, 2), T(FB, TS, LT1, G1, G1, 0, 29, 6, 2),
	T(FB, TS, LT1, G1, G1, 0, 89, 3, 2),
	T(FB, TS, LT1, CD14, G1, 0, 13, 3, 2), T(FB, TS, LT1, CD14, G1, 0, 146, 5, 2),
	T(FB, TC, LT1, G1, G1, 0, 4, 2, 2), T(FB, TC, LT1, G1, G1, 0, 5, 4, 2), T(FB, TC, LT1, G1, G1, 0, 28, 6, 2),
	T(FB, TC, LT1, G1, G1, 0, 88, 3, 2),
	T(FB, TC, LT1, CD14, G1, 0, 12, 3, 2), T(FB, TC, LT1, CD14, G1, 0, 145, 5, 2),
	T(FC, TS, LT1, G1, G1, 0, 7, 3, 2), T(FC, TS, LT1, G1, G1, 0, 8, 5, 2), T(FC, TS, LT1, G1, G1, 0, 29, 7, 2),
	T(FC, TS, LT1, G1, G1, 0, 89, 2, 2), T(FC, TS, LT1, G1, G1, 0, 142, 9, 2),
	T(FC, TS, LT1, G1, G1, 0, 144, 11, 2),
	T(FC, TS, LT1, CD14, G1, 0, 13, 2, 2), T(FC, TS, LT1, CD14, G1, 0, 146, 4, 2),
	T(FC, TC, LT1, G1, G1, 0, 4, 3, 2), T(FC, TC, LT1, G1, G1, 0, 5, 5, 2), T(FC, TC, LT1, G1, G1, 0, 28, 7, 2),
	T(FC, TC, LT1, G1, G1, 0, 88, 2, 2), T(FC, TC, LT1, G1, G1, 0, 141, 9, 2),
	T(FC, TC, LT1, G1, G1, 0, 143, 11, 2),
	T(FC, TC, LT1, CD14, G1, 0, 12, 2, 2), T(FC, TC, LT1, CD14, G1, 0, 145, 4, 2),
	/* semidiurnal */
	T(FB, TS, LT2, F8, G1, 0, 9, 3, 3), T(FB, TS, LT2, F8, G1, 0, 43, 5, 3), T(FB, TS, LT2, F8, G1, 0, 111, 7, 3),
	T(FB, TS, LT2, F8, G1, 0, 98, 4, 3),
	T(FB, TS, LT2, CD14, F8, 0, 34, 4, 3), T(FB, TS, LT2, CD14, F8, 0, 148, 6, 3),
	T(FB, TS, LT2, CD19, F8, 0, 37, 4, 3),
	T(FB, TC, LT2, F8, G1, 0, 6, 3, 3), T(FB, TC, LT2, F8, G1, 0, 42, 5, 3), T(FB, TC, LT2, F8, G1, 0, 110, 7, 3),
	T(FB, TC, LT2, F8, G1, 0, 96, 4, 3),
	T(FB, TC, LT2, CD14, F8, 0, 24, 4, 3), T(FB, TC, LT2, CD14, F8, 0, 147, 6, 3),
	T(FB, TC, LT2, CD19, F8, 0, 36, 4, 3),
	T(FC, TS, LT2, F8, G1, 0, 9, 4, 3), T(FC, TS, LT2, F8, G1, 0, 43, 6, 3), T(FC, TS, LT2, F8, G1, 0, 111, 8, 3),
	T(FC, TS, LT2, F8, G1, 0, 98, 3, 3),
	T(FC, TS, LT2, CD14, F8, 0, 34, 3, 3), T(FC, TS, LT2, CD14, F8, 0, 148, 5, 3),
	T(FC, TS, LT2, CD19, F8, 0, 37, 3, 3),
	T(FC, TC, LT2, F8, G1, 0, 6, 4, 3), T(FC, TC, LT2, F8, G1, 0, 42, 6, 3), T(FC, TC, LT2, F8, G1, 0, 110, 8, 3),
	T(FC, TC, LT2, F8, G1, 0, 96, 3, 3),
	T(FC, TC, LT2, CD14, F8, 0, 24, 3, 3), T(FC, TC, LT2, CD14, F8, 0, 147, 5, 3),
	T(FC, TC, LT2, CD19, F8, 0, 36, 3, 3),
	/* daily Ap */
	T(FB, T1, P0, APDF, G1, 0, 46, 3, 1), T(FB, T1, P0, APDF, G1, 0, 35, 5, 1),
	T(FB, TC, LT125, APDF, G1, 0, 122, 2, 2), T(FB, TC, LT125, APDF, G1, 0, 123, 4, 2),
	T(FB, TC, LT125, APDF, G1, 0, 124, 6, 2),
	T(FC, T1, P0, APDF, G1, 0, 46, 2, 1), T(FC, T1, P0, APDF, G1, 0, 35, 4, 1),
	T(FC, TS, LT125, APDF, G1, 0, 122, 3, 2), T(FC, TS, LT125, APDF, G1, 0, 123, 5, 2),
	T(FC, TS, LT125, APDF, G1, 0, 124, 7, 2),
};

/* GLBW5S: lower-atmosphere nodes. */
static const struct term low_terms[] = {
	T(FB, T1, P0, G1, G1, 0, 2, 3, 1), T(FB, T1, P0, G1, G1, 0, 3, 5, 1), T(FB, T1, P0, G1, G1, 0, 23, 7, 1),
	T(FC, T1, P0, G1, G1, 0, 2, 2, 1), T(FC, T1, P0, G1, G1, 0, 3, 4, 1), T(FC, T1, P0, G1, G1, 0, 23, 6, 1),
	T(FC, T1, P0, G1, G1, 0, 27, 3, 1), T(FC, T1, P0, G1, G1, 0, 15, 5, 1), T(FC, T1, P0, G1, G1, 0, 60, 7, 1),
	/* symmetrical annual */
	T(FC, T1, P0, CD32C, G1, 0, 48, 2, 1), T(FC, T1, P0, CD32C, G1, 0, 30, 4, 1),
	/* symmetrical semiannual */
	T(FB, T1, P0, CD18, G1, 0, 17, 3, 1), T(FB, T1, P0, CD18, G1, 0, 31, 5, 1),
	T(FC, T1, P0, CD18C, G1, 0, 17, 2, 1), T(FC, T1, P0, CD18C, G1, 0, 31, 4, 1),
	T(FC, T1, P0, CD18C, G1, 0, 50, 6, 1),
	/* asymmetrical annual */
	T(FB, T1, P0, CD14, G1, 0, 10, 2, 1), T(FB, T1, P0, CD14, G1, 0, 11, 4, 1),
	T(FC, T1, P0, CD14C, G1, 0, 10, 3, 1), T(FC, T1, P0, CD14C, G1, 0, 11, 5, 1),
	T(FC, T1, P0, CD14C, G1, 0, 21, 7, 1),
	/* asymmetrical semiannual */
	T(FC, T1, P0, CD39C, G1, 0, 38, 3, 1), T(FC, T1, P0, CD39C, G1, 0, 99, 5, 1),
	/* diurnal */
	T(FB, TS, LT1, G1, G1, 0, 7, 2, 2), T(FB, TS, LT1, G1, G1, 0, 8, 4, 2), T(FB, TS, LT1, G1, G1, 0, 29, 6, 2),
	T(FB, TS, LT1, G1, G1, 0, 89, 3, 2), T(FB, TS, LT1, CD25, G1, 0, 13, 3, 2),
	T(FB, TC, LT1, G1, G1, 0, 4, 2, 2), T(FB, TC, LT1, G1, G1, 0, 5, 4, 2), T(FB, TC, LT1, G1, G1, 0, 28, 6, 2),
	T(FB, TC, LT1, G1, G1, 0, 88, 3, 2), T(FB, TC, LT1, CD25, G1, 0, 12, 3, 2),
	T(FC, TS, LT1, G1, G1, 0, 7, 3, 2), T(FC, TS, LT1, G1, G1, 0, 8, 5, 2), T(FC, TS, LT1, G1, G1, 0, 29, 7, 2),
	T(FC, TS, LT1, G1, G1, 0, 89, 2, 2), T(FC, TS, LT1, CD25, G1, 0, 13, 2, 2),
	T(FC, TC, LT1, G1, G1, 0, 4, 3, 2), T(FC, TC, LT1, G1, G1, 0, 5, 5, 2), T(FC, TC, LT1, G1, G1, 0, 28, 7, 2),
	T(FC, TC, LT1, G1, G1, 0, 88, 2, 2), T(FC, TC, LT1, CD25, G1, 0, 12, 2, 2),
	/* semidiurnal */
	T(FB, TS, LT2, G1, G1, 0, 9, 3, 3), T(FB, TS, LT2, G1, G1, 0, 43, 5, 3), T(FB, TS, LT2, G1, G1, 0, 35, 7, 3),
	T(FB, TS, LT2, G1, G1, 0, 98, 4, 3), T(FB, TS, LT2, CD26, G1, 0, 34, 4, 3),
	T(FB, TS, LT2, CD19, G1, 0, 37, 4, 3),
	T(FB, TC, LT2, G1, G1, 0, 6, 3, 3), T(FB, TC, LT2, G1, G1, 0, 42, 5, 3), T(FB, TC, LT2, G1, G1, 0, 33, 7, 3),
	T(FB, TC, LT2, G1, G1, 0, 96, 4, 3), T(FB, TC, LT2, CD26, G1, 0, 24, 4, 3),
	T(FB, TC, LT2, CD19, G1, 0, 36, 4, 3),
	T(FC, TS, LT2, G1, G1, 0, 9, 4, 3), T(FC, TS, LT2, G1, G1, 0, 43, 6, 3), T(FC, TS, LT2, G1, G1, 0, 35, 8, 3),
	T(FC, TS, LT2, G1, G1, 0, 98, 3, 3), T(FC, TS, LT2, CD26, G1, 0, 34, 3, 3),
	T(FC, TS, LT2, CD19, G1, 0, 37, 3, 3),
	T(FC, TC, LT2, G1, G1, 0, 6, 4, 3), T(FC, TC, LT2, G1, G1, 0, 42, 6, 3), T(FC, TC, LT2, G1, G1, 0, 33, 8, 3),
	T(FC, TC, LT2, G1, G1, 0, 96, 3, 3), T(FC, TC, LT2, CD26, G1, 0, 24, 3, 3),
	T(FC, TC, LT2, CD19, G1, 0, 36, 3, 3),
	/* longitudinal (C field only) */
	T(FC, TS, LON1, G1, G1, 0, 91, 2, 2), T(FC, TS, LON1, G1, G1, 0, 92, 4, 2), T(FC, TS, LON1, G1, G1, 0, 93, 6, 2),
	T(FC, TS, LON1, G1, G1, 0, 78, 3, 2), T(FC, TS, LON1, G1, G1, 0, 79, 5, 2), T(FC, TS, LON1, G1, G1, 0, 80, 7, 2),
	T(FC, TS, LON1, CD64C, G1, 0, 58, 2, 2), T(FC, TS, LON1, CD64C, G1, 0, 61, 4, 2),
	T(FC, TS, LON1, CD64C, G1, 0, 63, 6, 2), T(FC, TS, LON1, CD64C, G1, 0, 52, 3, 2),
	T(FC, TS, LON1, CD64C, G1, 0, 54, 5, 2), T(FC, TS, LON1, CD64C, G1, 0, 56, 7, 2),
	T(FC, TS, LON1, CD87C, G1, 0, 81, 2, 2), T(FC, TS, LON1, CD87C, G1, 0, 84, 4, 2),
	T(FC, TS, LON1, CD87C, G1, 0, 86, 6, 2), T(FC, TS, LON1, CD87C, G1, 0, 69, 3, 2),
	T(FC, TS, LON1, CD87C, G1, 0, 71, 5, 2), T(FC, TS, LON1, CD87C, G1, 0, 73, 7, 2),
	T(FC, TC, LON1, G1, G1, 0, 65, 2, 2), T(FC, TC, LON1, G1, G1, 0, 66, 4, 2), T(FC, TC, LON1, G1, G1, 0, 67, 6, 2),
	T(FC, TC, LON1, G1, G1, 0, 75, 3, 2), T(FC, TC, LON1, G1, G1, 0, 76, 5, 2), T(FC, TC, LON1, G1, G1, 0, 77, 7, 2),
	T(FC, TC, LON1, CD64C, G1, 0, 57, 2, 2), T(FC, TC, LON1, CD64C, G1, 0, 59, 4, 2),
	T(FC, TC, LON1, CD64C, G1, 0, 62, 6, 2), T(FC, TC, LON1, CD64C, G1, 0, 51, 3, 2),
	T(FC, TC, LON1, CD64C, G1, 0, 53, 5, 2), T(FC, TC, LON1, CD64C, G1, 0, 55, 7, 2),
	T(FC, TC, LON1, CD87C, G1, 0, 74, 2, 2), T(FC, TC, LON1, CD87C, G1, 0, 82, 4, 2),
	T(FC, TC, LON1, CD87C, G1, 0, 85, 6, 2), T(FC, TC, LON1, CD87C, G1, 0, 68, 3, 2),
	T(FC, TC, LON1, CD87C, G1, 0, 70, 5, 2), T(FC, TC, LON1, CD87C, G1, 0, 72, 7, 2),
};

#undef T

enum family { EXO, NODE, LOW };

/* What one evaluation shares between parameter sets. */
struct state {
	double bt[NDEG][NORD], bp[NDEG][NORD];
	double slat;
	double day, ut_s, lon_deg, stl_h;
	double dfa, df, apd;
	double c[NPH], s[NPH];      /* field-independent phases (LT, longitude) */
};

static void vsh(double clat_th /* cos colat */, double slat_th /* sin colat */, struct state *v)
{
	double p[NDEG + 1][NORD];   /* P(n, m), n to 13 */
	for (int n = 0; n <= NDEG; n++)
		for (int m = 0; m < NORD; m++)
			p[n][m] = 0.0;
	p[0][0] = 1.0;
	for (int m = 0; m < NORD; m++) {
		if (m > 0)
			p[m][m] = p[m - 1][m - 1] * (2.0 * m - 1.0) * slat_th;
		p[m + 1][m] = p[m][m] * (2.0 * m + 1.0) * clat_th;
		for (int n = m + 2; n <= NDEG; n++)
			p[n][m] = ((2.0 * n - 1.0) * clat_th * p[n - 1][m] - (n + m - 1.0) * p[n - 2][m]) / (n - m);
	}
	for (int m = 0; m < NORD; m++) {
		v->bt[0][m] = v->bp[0][m] = 0.0;
		for (int n = 1; n < NDEG; n++) {
			if (m > n) {
				v->bt[n][m] = v->bp[n][m] = 0.0;
				continue;
			}
			double q = slat_th * sqrt((double)n * (n + 1.0));
			v->bt[n][m] = ((n - m + 1.0) * p[n + 1][m] - (n + 1.0) * clat_th * p[n][m]) / q;
			v->bp[n][m] = m * p[n][m] / q;
		}
	}
}

/* The daily-Ap function of one parameter set. */
static double apdf(const double *pb, double apd)
{
	if (apd == 0.0)
		return 0.0;
	double a = pb[43], b = pb[44];          /* PB44, PB45 */
	double e = a != 0.0 ? (exp(-a * apd) - 1.0) / a : -apd;   /* a -> 0 limit */
	return apd + (b - 1.0) * (apd + e);
}

/* One parameter set (pb = B coefficients, pc = C coefficients, 1-based
 * numbers k at pb[k-1]) -> w[0] meridional, w[1] zonal. */
static void family_eval(const struct umb_hwm93 *mdl, enum family fam, const double *pb, const double *pc,
			const struct state *v, double w[2])
{
	const double *pp[2] = { pb, pc };
	double g[2][NMOD];
	double c[2][NPH], s[2][NPH];
	for (int f = 0; f < 2; f++) {
		for (int i = 0; i < NMOD; i++)
			g[f][i] = 1.0;
		for (int i = 0; i < NPH; i++) {
			c[f][i] = v->c[i];
			s[f][i] = v->s[i];
		}
	}
	const double dr = mdl->dr, sr = mdl->sr, hr = mdl->hr, dgtr = mdl->dgtr;
	const double dfc = v->dfa + pb[19] * v->df;
	const double ap_f = apdf(pb, v->apd);
	const struct term *t;
	size_t nt;
	double cd14 = cos(dr * (v->day - pb[13])), cd18 = cos(2.0 * dr * (v->day - pb[17]));
	for (int f = 0; f < 2; f++) {
		g[f][CD14] = cd14;
		g[f][CD18] = cd18;
		g[f][APDF] = ap_f;
	}
	if (fam == EXO) {
		t = exo_terms;
		nt = sizeof exo_terms / sizeof exo_terms[0];
		static const struct { int id, k; } fx[] = {
			{ F1, 22 }, { F5, 48 }, { F7, 50 }, { F75, 83 }, { F8, 90 }, { F11, 81 }, { F12, 82 },
		};
		for (int f = 0; f < 2; f++) {
			const double *p = pp[f];
			for (size_t i = 0; i < sizeof fx / sizeof fx[0]; i++)
				g[f][fx[i].id] = 1.0 + p[fx[i].k - 1] * dfc;
			g[f][ASY1] = 1.0 + p[198] * v->slat;
			g[f][ASY2] = 1.0 + p[199] * v->slat;
			double ph = sr * (v->ut_s - p[71]);
			c[f][UT72] = cos(ph);
			s[f][UT72] = sin(ph);
			ph = sr * (v->ut_s - p[79]) + 2.0 * dgtr * v->lon_deg;
			c[f][UTL80] = cos(ph);
			s[f][UTL80] = sin(ph);
		}
		double ph = dgtr * (v->lon_deg - pb[63]);
		c[FB][LON64] = cos(ph);
		s[FB][LON64] = sin(ph);
		ph = sr * (v->ut_s - pb[75]);
		c[FB][UT76] = cos(ph);
		s[FB][UT76] = sin(ph);
	} else if (fam == NODE) {
		t = node_terms;
		nt = sizeof node_terms / sizeof node_terms[0];
		double cd19 = cos(2.0 * dr * (v->day - pb[18]));
		for (int f = 0; f < 2; f++) {
			g[f][CD19] = cd19;
			g[f][F8] = 1.0 + pp[f][89] * dfc;
			double ph = hr * (v->stl_h - pp[f][124]);
			c[f][LT125] = cos(ph);
			s[f][LT125] = sin(ph);
		}
	} else {
		t = low_terms;
		nt = sizeof low_terms / sizeof low_terms[0];
		const double day = v->day;
		const double gl[] = {
			[CD14C] = cos(dr * (day - pc[13])), [CD18C] = cos(2.0 * dr * (day - pc[17])),
			[CD19] = cos(2.0 * dr * (day - pb[18])), [CD25] = cos(dr * (day - pb[24])),
			[CD26] = cos(dr * (day - pb[25])), [CD32C] = cos(dr * (day - pc[31])),
			[CD39C] = cos(2.0 * dr * (day - pc[38])), [CD64C] = cos(dr * (day - pc[63])),
			[CD87C] = cos(2.0 * dr * (day - pc[86])),
		};
		for (int f = 0; f < 2; f++)
			for (int i = CD19; i <= CD87C; i++)
				g[f][i] = gl[i];
	}
	double um = 0.0, uz = 0.0;            /* u_theta, u_phi */
	double tag[NTAG][2] = { { 0 } };
	for (size_t i = 0; i < nt; i++, t++) {
		double a = pp[t->f][t->k - 1];
		if (a == 0.0)
			continue;
		a *= g[t->f][t->g1] * g[t->f][t->g2];
		double tf = 1.0, td = 0.0;
		if (t->tr == TC) {
			tf = c[t->f][t->ph];
			td = -s[t->f][t->ph];
		} else if (t->tr == TS) {
			tf = s[t->f][t->ph];
			td = c[t->f][t->ph];
		}
		double bt = v->bt[t->n][t->m], bp = v->bp[t->n][t->m];
		double dm, dz;
		if (t->f == FB) {
			dm = a * bt * tf;
			dz = a * bp * td;
		} else {
			dm = a * bp * td;
			dz = -a * bt * tf;
		}
		um += dm;
		uz += dz;
		tag[t->tag][0] += dm;
		tag[t->tag][1] += dz;
	}
	if (fam == EXO && ap_f != 0.0) {
		/* Ap cross terms of the C field: diurnal x PC122, longitudinal x
		 * PC61, UT x PC84, each times APDF */
		for (int j = 0; j < 2; j++) {
			double d = (tag[TDIU][j] * pc[121] + tag[TLNG][j] * pc[60] + tag[TUT][j] * pc[83]) * ap_f;
			if (j == 0)
				um += d;
			else
				uz += d;
		}
	}
	w[0] = -um;
	w[1] = uz;
}

/* Cubic spline through (x[i], y[i]), x ascending, n <= 16; end slopes d0,
 * d1 (NAN = natural end); value at xq. */
static double spline(const double *x, const double *y, int n, double d0, double d1, double xq)
{
	double y2[16], u[16];
	if (isnan(d0)) {
		y2[0] = u[0] = 0.0;
	} else {
		y2[0] = -0.5;
		u[0] = (3.0 / (x[1] - x[0])) * ((y[1] - y[0]) / (x[1] - x[0]) - d0);
	}
	for (int i = 1; i < n - 1; i++) {
		double sig = (x[i] - x[i - 1]) / (x[i + 1] - x[i - 1]);
		double pv = sig * y2[i - 1] + 2.0;
		y2[i] = (sig - 1.0) / pv;
		double dd = (y[i + 1] - y[i]) / (x[i + 1] - x[i]) - (y[i] - y[i - 1]) / (x[i] - x[i - 1]);
		u[i] = (6.0 * dd / (x[i + 1] - x[i - 1]) - sig * u[i - 1]) / pv;
	}
	double qn = 0.0, un = 0.0;
	if (!isnan(d1)) {
		qn = 0.5;
		un = (3.0 / (x[n - 1] - x[n - 2])) * (d1 - (y[n - 1] - y[n - 2]) / (x[n - 1] - x[n - 2]));
	}
	y2[n - 1] = (un - qn * u[n - 2]) / (qn * y2[n - 2] + 1.0);
	for (int k = n - 2; k >= 0; k--)
		y2[k] = y2[k] * y2[k + 1] + u[k];
	int lo = 0, hi = n - 1;
	while (hi - lo > 1) {
		int k = (hi + lo) / 2;
		if (x[k] > xq)
			hi = k;
		else
			lo = k;
	}
	double h = x[hi] - x[lo];
	double a = (x[hi] - xq) / h, b = (xq - x[lo]) / h;
	return a * y[lo] + b * y[hi] + ((a * a * a - a) * y2[lo] + (b * b * b - b) * y2[hi]) * h * h / 6.0;
}

/* Spline in the altitude through nodes z[0] > z[1] > ... (km), slopes per km
 * (NAN = natural). */
static double profile(const double *z, const double *w, int n, double dz0, double dz1, double alt)
{
	double x[16];
	double zdif = z[n - 1] - z[0];
	for (int k = 0; k < n; k++)
		x[k] = (z[k] - z[0]) / zdif;
	return spline(x, w, n, isnan(dz0) ? NAN : dz0 * zdif, isnan(dz1) ? NAN : dz1 * zdif, (alt - z[0]) / zdif);
}

static const double *pset_node(const struct umb_hwm93 *m, int k)   /* k-th 150-word node set */
{
	return m->p + 400 + 150 * k;
}

enum { NODE_ZL = 0, NODE_ZL_C, NODE_DZL, NODE_DZL_C, NODE_150 = 4, NODE_130 = 6, NODE_115 = 8,
       NODE_100 = 10, NODE_D100 = 12 };

void umb_hwm93_wind(const struct umb_hwm93 *m, const struct umb_hwm93_in *in, struct umb_hwm93_out *out)
{
	struct state v;
	const double rlat = m->dgtr * in->lat_deg;
	v.slat = sin(rlat);
	vsh(v.slat, cos(rlat), &v);
	v.day = in->doy;
	v.ut_s = in->ut_s;
	v.lon_deg = in->lon_deg;
	v.stl_h = in->stl_h;
	v.dfa = in->f107a - 150.0;
	v.df = in->f107 - in->f107a;
	v.apd = in->ap - 4.0;
	for (int h = 1; h <= 3; h++) {
		v.c[LT1 + h - 1] = cos(h * m->hr * in->stl_h);
		v.s[LT1 + h - 1] = sin(h * m->hr * in->stl_h);
	}
	for (int h = 1; h <= 2; h++) {
		v.c[LON1 + h - 1] = cos(h * m->dgtr * in->lon_deg);
		v.s[LON1 + h - 1] = sin(h * m->dgtr * in->lon_deg);
	}
	v.c[P0] = 1.0;
	v.s[P0] = 0.0;
	for (int i = UT72; i < NPH; i++)
		v.c[i] = v.s[i] = 0.0;

	const double alt = in->alt_km;
	double w[2], winf[2] = { 0, 0 }, wzl[2] = { 0, 0 }, wdzl[2] = { 0, 0 };
	double un1[2][5] = { { 0 } }, ugn1[2][2] = { { 0 } };   /* [component][node] */
	if (alt > m->zn1_km[4]) {
		family_eval(m, EXO, m->p, m->p + 200, &v, winf);
		const double *b = pset_node(m, NODE_ZL), *bd = pset_node(m, NODE_DZL);
		family_eval(m, NODE, b, pset_node(m, NODE_ZL_C), &v, w);
		for (int j = 0; j < 2; j++)
			wzl[j] = b[0] * winf[j] + w[j];
		family_eval(m, NODE, bd, pset_node(m, NODE_DZL_C), &v, w);
		for (int j = 0; j < 2; j++)
			wdzl[j] = bd[0] * winf[j] + w[j];
		if (alt >= m->zl_km) {
			const double x = m->s_per_km * (alt - m->zl_km), e = exp(-x);
			double r[2];
			for (int j = 0; j < 2; j++)
				r[j] = winf[j] + (wzl[j] - winf[j]) * e + (wzl[j] - winf[j] + wdzl[j]) * x * e;
			out->meridional_m_s = r[0];
			out->zonal_m_s = r[1];
			return;
		}
		const double *b150 = pset_node(m, NODE_150);
		family_eval(m, NODE, b150, pset_node(m, NODE_150 + 1), &v, w);
		for (int j = 0; j < 2; j++) {
			un1[j][0] = wzl[j];
			ugn1[j][0] = wdzl[j] * m->s_per_km;
			un1[j][1] = b150[0] * winf[j] + w[j];
		}
		family_eval(m, NODE, pset_node(m, NODE_130), pset_node(m, NODE_130 + 1), &v, w);
		un1[0][2] = w[0];
		un1[1][2] = w[1];
		family_eval(m, NODE, pset_node(m, NODE_115), pset_node(m, NODE_115 + 1), &v, w);
		un1[0][3] = w[0];
		un1[1][3] = w[1];
	}
	/* the 100 km node and its derivative enter when the altitude is at
	 * or above the fourth lower node (75 km) */
	const int nnn = 3;
	double un2[2][14], ugn2_top[2];
	if (alt >= m->zn2_km[nnn]) {
		family_eval(m, NODE, pset_node(m, NODE_100), pset_node(m, NODE_100 + 1), &v, w);
		un1[0][4] = w[0];
		un1[1][4] = w[1];
		family_eval(m, NODE, pset_node(m, NODE_D100), pset_node(m, NODE_D100 + 1), &v, w);
		ugn1[0][1] = w[0];
		ugn1[1][1] = w[1];
		if (alt > m->zn1_km[4]) {
			out->meridional_m_s = profile(m->zn1_km, un1[0], 5, ugn1[0][0], ugn1[0][1], alt);
			out->zonal_m_s = profile(m->zn1_km, un1[1], 5, ugn1[1][0], ugn1[1][1], alt);
			return;
		}
		for (int j = 0; j < 2; j++) {
			un2[j][0] = un1[j][4];
			ugn2_top[j] = ugn1[j][1];
		}
	} else {
		for (int j = 0; j < 2; j++) {
			un2[j][0] = 0.0;
			ugn2_top[j] = NAN;
		}
	}
	/* lower nodes: NNN on each side of the altitude (1-based as the model) */
	int iz = 14;
	for (int i = 1; i <= 14; i++)
		if (alt > m->zn2_km[i - 1]) {
			iz = i;
			break;
		}
	int s0 = iz - 1 < iz - nnn ? iz - 1 : iz - nnn;
	if (s0 < 1)
		s0 = 1;
	int e0 = iz - 1 + nnn > s0 + 1 ? iz - 1 + nnn : s0 + 1;
	if (e0 > 14)
		e0 = 14;
	for (int i = s0 > 2 ? s0 : 2; i <= e0; i++) {
		const double *col = m->p + 2500 + 100 * 2 * (i - 2);
		family_eval(m, LOW, col, col + 100, &v, w);
		un2[0][i - 1] = w[0];
		un2[1][i - 1] = w[1];
	}
	const int nn = e0 - s0 + 1;
	out->meridional_m_s = profile(m->zn2_km + s0 - 1, un2[0] + s0 - 1, nn, ugn2_top[0], NAN, alt);
	out->zonal_m_s = profile(m->zn2_km + s0 - 1, un2[1] + s0 - 1, nn, ugn2_top[1], NAN, alt);
}

enum umb_status umb_hwm93_check(const struct umb_hwm93_in *in, struct umb_err *err)
{
	if (!(in->alt_km >= 0.0 && in->alt_km <= UMB_HWM93_ALT_MAX_KM))
		return umb_err_set(err, UMB_ERR_RANGE, "HWM93: altitude %g km outside 0..%g km", in->alt_km,
				   UMB_HWM93_ALT_MAX_KM);
	if (!(in->lat_deg >= -90.0 && in->lat_deg <= 90.0))
		return umb_err_set(err, UMB_ERR_RANGE, "HWM93: latitude %g deg outside -90..90", in->lat_deg);
	if (!isfinite(in->lon_deg) || fabs(in->lon_deg) > 1e6)
		return umb_err_set(err, UMB_ERR_RANGE, "HWM93: longitude %g deg not a finite angle", in->lon_deg);
	if (!isfinite(in->stl_h) || fabs(in->stl_h) > 1e6)
		return umb_err_set(err, UMB_ERR_RANGE, "HWM93: local time %g h not finite", in->stl_h);
	if (!(in->doy >= 1.0 && in->doy < 367.0))
		return umb_err_set(err, UMB_ERR_RANGE, "HWM93: day of year %g outside 1..366", in->doy);
	if (!(in->ut_s >= 0.0 && in->ut_s <= 86400.0))
		return umb_err_set(err, UMB_ERR_RANGE, "HWM93: UT %g s outside 0..86400", in->ut_s);
	if (!(in->f107a > 0.0 && in->f107a < 1000.0) || !(in->f107 > 0.0 && in->f107 < 1000.0))
		return umb_err_set(err, UMB_ERR_RANGE, "HWM93: F10.7 %g / %g sfu outside 0..1000 (exclusive)",
				   in->f107, in->f107a);
	if (!(in->ap >= 0.0 && in->ap <= 400.0))
		return umb_err_set(err, UMB_ERR_RANGE, "HWM93: Ap %g outside 0..400", in->ap);
	return UMB_OK;
}

enum umb_status umb_hwm93_eval(const struct umb_hwm93 *m, double doy, double ut_s, double alt_km,
			       double lat_deg, double lon_deg, double f107a, double f107, double ap,
			       struct umb_hwm93_out *out, struct umb_hwm93_out *quiet, struct umb_err *err)
{
	struct umb_hwm93_in in = { doy, ut_s, alt_km, lat_deg, lon_deg, ut_s / 3600.0 + lon_deg / 15.0,
				   f107a, f107, ap };
	enum umb_status st = umb_hwm93_check(&in, err);
	if (st)
		return st;
	umb_hwm93_wind(m, &in, out);
	if (quiet) {
		in.ap = 4.0;
		umb_hwm93_wind(m, &in, quiet);
	}
	return UMB_OK;
}
