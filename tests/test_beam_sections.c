/* Beam section properties from *BEAM SECTION shapes (elem_section.c) against outside
 * oracles: textbook closed forms (rectangle with Saint-Venant's exact torsion series,
 * circle, annulus, Cowper's shear factors, Bredt's thin-wall torsion) and, for the
 * sections with unequal walls or flanges, a numerical integration of the area and second
 * moments over a fine raster of the cross-section drawn here. Bad dimensions are errors. */
#include "testlib.h"
#include "fem/elements/fem_element.h"
#include "util/fh_math.h"

static const double NU = 0.3;

/* Raster integration of A, int y^2 (I11), int x^2 (I22) about the centroid; inside(x, y)
 * says whether a point is in the section, over the box [x0,x1] x [y0,y1]. */
typedef int (*inside_fn)(const double *d, double x, double y);
static void raster(inside_fn in, const double *d, double x0, double x1, double y0, double y1, double out[4])
{
    /* cells of 1e-4: every wall below is a whole number of cells */
    int nx = (int)lround((x1 - x0) / 1e-4), ny = (int)lround((y1 - y0) / 1e-4);
    double hx = (x1 - x0) / nx, hy = (y1 - y0) / ny, A = 0, Sx = 0, Sy = 0, Ixx = 0, Iyy = 0, Ixy = 0;
    for (int i = 0; i < nx; i++)
        for (int j = 0; j < ny; j++) {
            double x = x0 + (i + 0.5) * hx, y = y0 + (j + 0.5) * hy;
            if (!in(d, x, y)) continue;
            double a = hx * hy;
            A += a; Sx += a * x; Sy += a * y; Ixx += a * y * y; Iyy += a * x * x; Ixy += a * x * y;
        }
    double xc = Sx / A, yc = Sy / A;
    out[0] = A;
    out[1] = Ixx - A * yc * yc;
    out[2] = Iyy - A * xc * xc;
    out[3] = Ixy - A * xc * yc;
}

/* BOX a, b, t1 (+x wall), t2 (+y), t3 (-x), t4 (-y), centred on the outer rectangle. */
static int in_box(const double *d, double x, double y)
{
    double a = d[0], b = d[1];
    int outer = fabs(x) <= a / 2 && fabs(y) <= b / 2;
    int inner = x > -a / 2 + d[4] && x < a / 2 - d[2] && y > -b / 2 + d[5] && y < b / 2 - d[3];
    return outer && !inner;
}
/* I: l, h, b1, b2, t1, t2, t3 with the bottom flange at y = 0. */
static int in_i(const double *d, double x, double y)
{
    double h = d[1], b1 = d[2], b2 = d[3], t1 = d[4], t2 = d[5], t3 = d[6];
    if (y < 0 || y > h) return 0;
    if (y <= t1) return fabs(x) <= b1 / 2;
    if (y >= h - t2) return fabs(x) <= b2 / 2;
    return fabs(x) <= t3 / 2;
}

static void props(const char *name, fem_beam_shape s, const double *d, int nd, fem_beam_props *p)
{
    fh_error err = {0};
    char label[120];
    snprintf(label, sizeof label, "%s section properties are computed", name);
    int rc = fem_beam_section_props(s, d, nd, NU, p, &err);
    test_check(rc == 0, label, "%s", rc ? err.msg : "");
}

int main(void)
{
    test_plan(34);
    fem_beam_props p;
    double rect[2] = {0.05, 0.08};
    props("RECT", FEM_BEAM_RECT, rect, 2, &p);
    double a = rect[0], b = rect[1], sum = 0;
    for (int n = 1; n < 99; n += 2) sum += tanh(n * FH_PI * b / (2 * a)) / pow(n, 5);   /* a is the short side */
    test_close("RECT area a b", p.A, a * b, 1e-12);
    test_close("RECT I11 = a b^3/12 (b along n2)", p.I11, a * b * b * b / 12, 1e-12);
    test_close("RECT I22 = b a^3/12", p.I22, b * a * a * a / 12, 1e-12);
    test_close("RECT torsion constant against Saint-Venant's series", p.J,
               b * a * a * a / 3 * (1 - 192 / pow(FH_PI, 5) * (a / b) * sum), 0.005);
    test_close("RECT shear factor (Cowper)", p.k1, 10 * (1 + NU) / (12 + 11 * NU), 1e-12);

    double circ[1] = {0.03};
    props("CIRC", FEM_BEAM_CIRC, circ, 1, &p);
    test_close("CIRC I = pi r^4/4", p.I11, FH_PI * pow(0.03, 4) / 4, 1e-12);
    test_close("CIRC J = pi r^4/2", p.J, FH_PI * pow(0.03, 4) / 2, 1e-12);
    test_close("CIRC shear factor (Cowper)", p.k2, 6 * (1 + NU) / (7 + 6 * NU), 1e-12);

    double pipe[2] = {0.1, 0.0001};   /* thin: r/t = 1000 */
    props("PIPE", FEM_BEAM_PIPE, pipe, 2, &p);
    double rm = 0.1 - 0.00005;
    test_close("thin PIPE area 2 pi r_m t", p.A, 2 * FH_PI * rm * 0.0001, 1e-6);
    test_close("thin PIPE I = pi r_m^3 t", p.I11, FH_PI * rm * rm * rm * 0.0001, 1e-6);
    test_close("thin PIPE J = 2 pi r_m^3 t", p.J, 2 * FH_PI * rm * rm * rm * 0.0001, 1e-6);
    test_close("thin PIPE shear factor tends to 2(1+nu)/(4+3nu)", p.k1, 2 * (1 + NU) / (4 + 3 * NU), 1e-3);
    double thick[2] = {0.1, 0.1};     /* a solid circle written as a pipe */
    props("PIPE", FEM_BEAM_PIPE, thick, 2, &p);
    test_close("PIPE with t = r is the solid circle", p.I22, FH_PI * 1e-4 / 4, 1e-12);
    test_close("PIPE with t = r has the circle's shear factor", p.k2, 6 * (1 + NU) / (7 + 6 * NU), 1e-12);

    double box[6] = {0.3, 0.5, 0.01, 0.03, 0.012, 0.02}, r[4];
    props("BOX", FEM_BEAM_BOX, box, 6, &p);
    raster(in_box, box, -0.15, 0.15, -0.25, 0.25, r);
    test_close("BOX area against raster integration", p.A, r[0], 1e-6);
    test_close("BOX I11 about the centroid against raster integration", p.I11, r[1], 1e-6);
    test_close("BOX I22 about the centroid against raster integration", p.I22, r[2], 1e-6);
    test_check(fabs(p.I12 - r[3]) < 1e-6 * p.I22 && fabs(r[3]) > 1e-3 * p.I22,
               "BOX with all walls different: product of inertia I12 against raster integration", "got %.6g, want %.6g",
               p.I12, r[3]);
    double eqbox[6] = {0.3, 0.5, 0.01, 0.01, 0.01, 0.01};
    props("BOX", FEM_BEAM_BOX, eqbox, 6, &p);
    double am = 0.29, bm = 0.49;
    test_close("BOX torsion constant (Bredt) 4 Am^2 t / perimeter", p.J, 4 * am * am * bm * bm * 0.01 / (2 * (am + bm)), 1e-12);

    double ibeam[7] = {0.2, 0.4, 0.2, 0.15, 0.02, 0.015, 0.01};
    props("I", FEM_BEAM_I, ibeam, 7, &p);
    raster(in_i, ibeam, -0.1, 0.1, 0, 0.4, r);
    test_close("I area against raster integration", p.A, r[0], 1e-6);
    test_close("I I11 about the centroid against raster integration", p.I11, r[1], 1e-6);
    test_close("I I22 against raster integration", p.I22, r[2], 1e-6);
    double hw = 0.4 - 0.0175;
    test_close("I torsion constant (open thin-walled sum b t^3/3)", p.J,
               (0.2 * 8e-6 + 0.15 * 3.375e-6 + hw * 1e-6) / 3, 1e-12);

    fh_error err = {0};
    double bad[2] = {0.05, -0.01};
    test_check(fem_beam_section_props(FEM_BEAM_RECT, rect, 1, NU, &p, &err) != 0, "RECT with one dimension is an error", "%s", err.msg);
    test_check(fem_beam_section_props(FEM_BEAM_RECT, bad, 2, NU, &p, &err) != 0, "RECT with a negative side is an error", "%s", err.msg);
    double fat[2] = {0.1, 0.2};
    test_check(fem_beam_section_props(FEM_BEAM_PIPE, fat, 2, NU, &p, &err) != 0, "PIPE wall thicker than the radius is an error", "%s", err.msg);
    double tight[6] = {0.1, 0.1, 0.06, 0.01, 0.06, 0.01};
    test_check(fem_beam_section_props(FEM_BEAM_BOX, tight, 6, NU, &p, &err) != 0, "BOX walls that do not fit are an error", "%s", err.msg);
    return test_summary();
}
