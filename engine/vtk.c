/* engine/vtk.c — ParaView output: see vtk.h. The geometry comes from the
 * elements' fx_draw callbacks (the renderer's own source), the values from
 * their point_data and, for tethers, the fx_tether fields every model shares. */
#include "vtk.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "flex.h"
#include "membrane.h"

/* a growable polydata piece: points, cells of one kind, per-point and per-cell arrays */
typedef struct buf { double *d; size_t n, cap; } buf;

static int push(buf *b, double x)
{
    if (b->n == b->cap) {
        size_t nc = b->cap ? 2 * b->cap : 256;
        double *p = realloc(b->d, nc * sizeof *p);
        if (!p) return -1;
        b->d = p;
        b->cap = nc;
    }
    b->d[b->n++] = x;
    return 0;
}

enum { MAX_ARR = 4 };
typedef struct piece {
    buf pts;               /* 3 per point */
    buf conn, offs;        /* cell connectivity and end offsets */
    int lines;             /* 1: <Lines>, 0: <Polys> (2: <Verts>) */
    buf verts;             /* point indices drawn as vertices (bodies without a shape) */
    buf vbody;             /* their "body" values (VTK orders cells verts first) */
    const char *pname[MAX_ARR]; int pcomp[MAX_ARR]; buf pdat[MAX_ARR]; int np_arr;
    const char *cname[MAX_ARR]; buf cdat[MAX_ARR]; int nc_arr;
    int oom;
} piece;

static void piece_free(piece *p)
{
    free(p->pts.d); free(p->conn.d); free(p->offs.d); free(p->verts.d); free(p->vbody.d);
    for (int i = 0; i < MAX_ARR; i++) { free(p->pdat[i].d); free(p->cdat[i].d); }
    memset(p, 0, sizeof *p);
}

static int npts(const piece *p) { return (int)(p->pts.n / 3); }

static int add_pt(piece *p, const double x[3])
{
    if (push(&p->pts, x[0]) || push(&p->pts, x[1]) || push(&p->pts, x[2])) p->oom = 1;
    return npts(p) - 1;
}

static void add_cell(piece *p, const int *ids, int n)
{
    for (int i = 0; i < n; i++)
        if (push(&p->conn, ids[i])) p->oom = 1;
    if (push(&p->offs, (double)p->conn.n)) p->oom = 1;
}

static buf *parr(piece *p, const char *name, int ncomp)
{
    for (int i = 0; i < p->np_arr; i++)
        if (!strcmp(p->pname[i], name)) return &p->pdat[i];
    if (p->np_arr == MAX_ARR) return NULL;
    p->pname[p->np_arr] = name;
    p->pcomp[p->np_arr] = ncomp;
    return &p->pdat[p->np_arr++];
}

static void cell_val(piece *p, const char *name, double v)
{
    int i = 0;
    while (i < p->nc_arr && strcmp(p->cname[i], name)) i++;
    if (i == p->nc_arr) {
        if (i == MAX_ARR) return;
        p->cname[p->nc_arr++] = name;
    }
    if (push(&p->cdat[i], v)) p->oom = 1;
}

/* ---- the writer ---- */

enum { PART_BODIES, PART_PANELS, PART_TETHERS, PART_MEMBRANE, NPART };
static const char *const part_name[NPART] = {"bodies", "panels", "tethers", "membrane"};

struct fx_vtk {
    char dir[1024];
    FILE *pvd;
    long step;
    piece p[NPART];
    const fx_elem *cur;    /* element being drawn */
    int cur_part, cur_first, cur_n; /* its first point and point count in that part */
};

static void fmt(FILE *f, double x)
{
    if (isfinite(x)) fprintf(f, " %.17g", x == 0 ? 0.0 : x);
    else fprintf(f, " nan");
}

static void write_array(FILE *f, const char *name, int ncomp, const buf *b, int as_int)
{
    fprintf(f, "        <DataArray type=\"%s\" Name=\"%s\"", as_int ? "Int64" : "Float64", name);
    if (ncomp > 1) fprintf(f, " NumberOfComponents=\"%d\"", ncomp);
    fprintf(f, " format=\"ascii\">\n         ");
    for (size_t i = 0; i < b->n; i++) {
        if (as_int) fprintf(f, " %ld", (long)b->d[i]);
        else fmt(f, b->d[i]);
        if (i % 12 == 11 && i + 1 < b->n) fprintf(f, "\n         ");
    }
    fprintf(f, "\n        </DataArray>\n");
}

static int write_piece(fx_vtk *v, int part, const fx_world *w, fx_err *err)
{
    piece *p = &v->p[part];
    char path[1200], tmp[1210];
    snprintf(path, sizeof path, "%s/%s_%06ld.vtp", v->dir, part_name[part], v->step);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *f = fopen(tmp, "w");
    if (!f) return fx_errf(err, FX_EIO, "--vtk: %s: cannot write (%s)", tmp, strerror(errno));
    int ncells = (int)p->offs.n, nverts = (int)p->verts.n;
    for (int i = 0; i < p->np_arr; i++) /* pieces that lacked an array: NaN */
        while (p->pdat[i].n < (size_t)npts(p) * p->pcomp[i]) push(&p->pdat[i], NAN);
    fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <PolyData>\n");
    if (part == PART_BODIES) {
        /* the body names, in the order of the "body" index */
        fprintf(f, "    <FieldData>\n      <Array type=\"String\" Name=\"names\" NumberOfTuples=\"%d\" format=\"ascii\">\n       ", w->nbodies);
        for (int i = 0; i < w->nbodies; i++) {
            for (const char *c = w->bodies[i]->name; *c; c++) fprintf(f, " %d", (unsigned char)*c);
            fprintf(f, " 0");
        }
        fprintf(f, "\n      </Array>\n      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">");
    } else {
        fprintf(f, "    <FieldData>\n      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">");
    }
    fmt(f, w->t);
    fprintf(f, " </DataArray>\n    </FieldData>\n");
    fprintf(f, "    <Piece NumberOfPoints=\"%d\" NumberOfVerts=\"%d\" NumberOfLines=\"%d\" NumberOfStrips=\"0\" NumberOfPolys=\"%d\">\n",
            npts(p), nverts ? nverts : 0, p->lines ? ncells : 0, p->lines ? 0 : ncells);
    fprintf(f, "      <Points>\n");
    write_array(f, "Points", 3, &p->pts, 0);
    fprintf(f, "      </Points>\n      <PointData>\n");
    for (int i = 0; i < p->np_arr; i++) write_array(f, p->pname[i], p->pcomp[i], &p->pdat[i], 0);
    fprintf(f, "      </PointData>\n      <CellData>\n");
    /* cell arrays run over verts first, then lines or polys (VTK's order) */
    for (int i = 0; i < p->nc_arr; i++) {
        buf all = {0};
        for (size_t k = 0; k < p->vbody.n; k++) push(&all, p->vbody.d[k]);
        for (size_t k = 0; k < p->cdat[i].n; k++) push(&all, p->cdat[i].d[k]);
        write_array(f, p->cname[i], 1, &all, 0);
        free(all.d);
    }
    if (!p->nc_arr && p->vbody.n) write_array(f, "body", 1, &p->vbody, 0);
    fprintf(f, "      </CellData>\n");
    if (nverts) {
        buf off = {0};
        for (int i = 1; i <= nverts; i++) push(&off, i);
        fprintf(f, "      <Verts>\n");
        write_array(f, "connectivity", 1, &p->verts, 1);
        write_array(f, "offsets", 1, &off, 1);
        fprintf(f, "      </Verts>\n");
        free(off.d);
    }
    fprintf(f, "      <%s>\n", p->lines ? "Lines" : "Polys");
    write_array(f, "connectivity", 1, &p->conn, 1);
    write_array(f, "offsets", 1, &p->offs, 1);
    fprintf(f, "      </%s>\n    </Piece>\n  </PolyData>\n</VTKFile>\n", p->lines ? "Lines" : "Polys");
    int bad = ferror(f);
    if (fclose(f) || bad || rename(tmp, path)) {
        remove(tmp);
        return fx_errf(err, FX_EIO, "--vtk: %s: cannot write (%s)", path, strerror(errno));
    }
    fprintf(v->pvd, "    <DataSet timestep=\"%.17g\" part=\"%d\" name=\"%s\" file=\"%s_%06ld.vtp\"/>\n", w->t, part,
            part_name[part], part_name[part], v->step);
    return FX_OK;
}

/* ---- bodies as their shapes ---- */

static void body_pt(piece *p, const fx_body *b, double x, double y, double z)
{
    double g[3] = {x, y, z}, o[3];
    fx_body_point_w(b, g, o);
    add_pt(p, o);
}

/* A point given in a geom's frame (ODE: position + row-major 4-padded rotation). */
static void geom_pt(piece *p, dGeomID g, double x, double y, double z)
{
    const dReal *c = dGeomGetPosition(g), *R = dGeomGetRotation(g);
    double o[3] = {c[0] + R[0] * x + R[1] * y + R[2] * z, c[1] + R[4] * x + R[5] * y + R[6] * z,
                   c[2] + R[8] * x + R[9] * y + R[10] * z};
    add_pt(p, o);
}

static void box_cells(piece *p, int base, int idx)
{
    static const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (int f = 0; f < 6; f++) {
        int q[4];
        for (int k = 0; k < 4; k++) q[k] = base + faces[f][k];
        add_cell(p, q, 4);
        cell_val(p, "body", idx);
    }
}

/* A box of sides dims centred at c (the body's geometric frame, along its axes). */
static void body_box(piece *p, const fx_body *b, const double c[3], const double dims[3], int idx)
{
    int base = npts(p);
    for (int k = 0; k < 8; k++)
        body_pt(p, b, c[0] + (k & 1 ? 0.5 : -0.5) * dims[0], c[1] + (k & 2 ? 0.5 : -0.5) * dims[1],
                c[2] + (k & 4 ? 0.5 : -0.5) * dims[2]);
    box_cells(p, base, idx);
}

static void body_shape(piece *p, const fx_body *b, int idx)
{
    int base = npts(p);
    const double *d = b->dims;
    /* a body whose ODE geoms are not its own shape (the sweeper's composite
     * stack, a scene frame with collide = 1): its boxes as ODE places them */
    if (!b->geom && dBodyGetFirstGeom(b->id)) {
        int any = 0;
        for (dGeomID g = dBodyGetFirstGeom(b->id); g; g = dBodyGetNextGeom(g)) {
            if (dGeomGetClass(g) != dBoxClass) continue;
            dVector3 L;
            dGeomBoxGetLengths(g, L);
            int gb = npts(p);
            for (int k = 0; k < 8; k++)
                geom_pt(p, g, (k & 1 ? 0.5 : -0.5) * L[0], (k & 2 ? 0.5 : -0.5) * L[1], (k & 4 ? 0.5 : -0.5) * L[2]);
            box_cells(p, gb, idx);
            any = 1;
        }
        if (any) return;
    }
    if (b->shape == FX_SHAPE_FRAME || b->shape == FX_SHAPE_FRAME_2D) {
        /* a frame without geoms of its own: its bars as boxes, the builder's
         * (and the renderer's) layout, flex/membrane.c */
        double c[FX_FRAME_MAX_BARS][3], dm[FX_FRAME_MAX_BARS][3];
        int nb = fx_membrane_body_bars(b, c, dm);
        for (int k = 0; k < nb; k++) body_box(p, b, c[k], dm[k], idx);
    } else if (b->shape == FX_SHAPE_BOX) {
        static const double o[3] = {0, 0, 0};
        body_box(p, b, o, d, idx);
    } else if (b->shape == FX_SHAPE_SPHERE) {
        enum { NU = 16, NV = 8 };
        double r = d[0];
        for (int j = 0; j <= NV; j++)
            for (int i = 0; i < NU; i++) {
                double th = M_PI * j / NV, ph = 2 * M_PI * i / NU;
                body_pt(p, b, r * sin(th) * cos(ph), r * sin(th) * sin(ph), r * cos(th));
            }
        for (int j = 0; j < NV; j++)
            for (int i = 0; i < NU; i++) {
                int q[4] = {base + j * NU + i, base + (j + 1) * NU + i, base + (j + 1) * NU + (i + 1) % NU,
                            base + j * NU + (i + 1) % NU};
                add_cell(p, q, 4);
                cell_val(p, "body", idx);
            }
    } else if (b->shape == FX_SHAPE_CYLINDER) {
        enum { NS = 16 };
        double r = d[0], hl = 0.5 * d[1];
        for (int e = 0; e < 2; e++)
            for (int i = 0; i < NS; i++) body_pt(p, b, r * cos(2 * M_PI * i / NS), r * sin(2 * M_PI * i / NS), e ? hl : -hl);
        for (int i = 0; i < NS; i++) {
            int q[4] = {base + i, base + (i + 1) % NS, base + NS + (i + 1) % NS, base + NS + i};
            add_cell(p, q, 4);
            cell_val(p, "body", idx);
        }
        int cap[2][NS];
        for (int i = 0; i < NS; i++) { cap[0][i] = base + NS - 1 - i; cap[1][i] = base + NS + i; }
        for (int e = 0; e < 2; e++) { add_cell(p, cap[e], NS); cell_val(p, "body", idx); }
    } else if (b->shape == FX_SHAPE_CAPSULE) {
        /* rings from the top pole to the bottom one: the upper hemisphere
         * moved up by half the cylinder length, the lower one down (the
         * equator twice, once each side: the cylinder part between them) */
        enum { NU = 16, NV = 8 };
        double r = d[0], hl = 0.5 * d[1];
        for (int k = 0; k <= NV + 1; k++) {
            int j = k <= NV / 2 ? k : k - 1;
            double th = M_PI * j / NV, z = r * cos(th) + (k <= NV / 2 ? hl : -hl);
            for (int i = 0; i < NU; i++) {
                double ph = 2 * M_PI * i / NU;
                body_pt(p, b, r * sin(th) * cos(ph), r * sin(th) * sin(ph), z);
            }
        }
        for (int k = 0; k <= NV; k++)
            for (int i = 0; i < NU; i++) {
                int q[4] = {base + k * NU + i, base + (k + 1) * NU + i, base + (k + 1) * NU + (i + 1) % NU,
                            base + k * NU + (i + 1) % NU};
                add_cell(p, q, 4);
                cell_val(p, "body", idx);
            }
    } else {
        body_pt(p, b, 0, 0, 0);
        if (push(&p->verts, base) || push(&p->vbody, idx)) p->oom = 1;
    }
}

/* ---- elements through fx_draw ---- */

static void cb_polyline(void *ctx, const double *pts, int n, double value)
{
    fx_vtk *v = ctx;
    (void)value;
    int part = !strcmp(v->cur->ops->kind, "membrane") ? PART_MEMBRANE : PART_TETHERS;
    piece *p = &v->p[part];
    p->lines = 1;
    v->cur_part = part;
    v->cur_first = npts(p);
    v->cur_n = n;
    int *ids = malloc((size_t)n * sizeof *ids);
    if (!ids) { p->oom = 1; return; }
    for (int i = 0; i < n; i++) ids[i] = add_pt(p, pts + 3 * i);
    add_cell(p, ids, n);
    free(ids);
    if (!strncmp(v->cur->ops->kind, "tether", 6)) {
        const fx_tether *t = (const fx_tether *)v->cur;
        cell_val(p, "tension", t->tension_b);
        cell_val(p, "tension_a", t->tension_a);
        cell_val(p, "slack", t->slack);
    }
}

static void cb_strip(void *ctx, const double *a, const double *b, int n)
{
    fx_vtk *v = ctx;
    piece *p = &v->p[PART_PANELS];
    v->cur_part = PART_PANELS;
    v->cur_first = npts(p);
    v->cur_n = n;
    int base = npts(p);
    for (int k = 0; k < n; k++) add_pt(p, a + 3 * k);
    for (int k = 0; k < n; k++) add_pt(p, b + 3 * k);
    for (int k = 0; k + 1 < n; k++) {
        int q[4] = {base + k, base + k + 1, base + n + k + 1, base + n + k};
        add_cell(p, q, 4);
    }
}

static void cb_mesh(void *ctx, const double *pts, int nx, int ny)
{
    fx_vtk *v = ctx;
    piece *p = &v->p[PART_MEMBRANE];
    v->cur_part = PART_MEMBRANE;
    v->cur_first = npts(p);
    v->cur_n = nx * ny;
    int base = npts(p);
    for (int i = 0; i < nx * ny; i++) add_pt(p, pts + 3 * i);
    for (int j = 0; j + 1 < ny; j++)
        for (int i = 0; i + 1 < nx; i++) {
            int q[4] = {base + j * nx + i, base + j * nx + i + 1, base + (j + 1) * nx + i + 1, base + (j + 1) * nx + i};
            add_cell(p, q, 4);
        }
}

static void cb_point_data(void *ctx, const char *name, const char *unit, const double *x, int n, int ncomp)
{
    fx_vtk *v = ctx;
    (void)unit;
    piece *p = &v->p[v->cur_part];
    buf *b = parr(p, name, ncomp);
    if (!b) return;
    /* a strip has two rows per station: the same value for both */
    int rows = v->cur_part == PART_PANELS ? 2 : 1;
    if (n != v->cur_n) return;
    /* keep the array aligned with the points: pad what earlier pieces lacked */
    while (b->n < (size_t)v->cur_first * ncomp) if (push(b, NAN)) { p->oom = 1; return; }
    for (int r = 0; r < rows; r++)
        for (int i = 0; i < n * ncomp; i++)
            if (push(b, x[i])) p->oom = 1;
}

fx_vtk *fx_vtk_open(const char *out_dir, fx_err *err)
{
    fx_vtk *v = calloc(1, sizeof *v);
    if (!v) { fx_errf(err, FX_ENOMEM, "out of memory"); return NULL; }
    if (strlen(out_dir) > 900) { fx_errf(err, FX_EIO, "--vtk: %.40s...: path too long", out_dir); free(v); return NULL; }
    snprintf(v->dir, sizeof v->dir, "%s/vtk", out_dir);
    if (mkdir(v->dir, 0777) && errno != EEXIST) {
        fx_errf(err, FX_EIO, "--vtk: %s: cannot create (%s)", v->dir, strerror(errno));
        free(v);
        return NULL;
    }
    /* files of an earlier run in the same --out would be listed by nobody but confuse a reader */
    DIR *dp = opendir(v->dir);
    if (dp) {
        struct dirent *e;
        char path[1400];
        while ((e = readdir(dp))) {
            size_t l = strlen(e->d_name);
            if (l > 4 && !strcmp(e->d_name + l - 4, ".vtp")) {
                snprintf(path, sizeof path, "%s/%s", v->dir, e->d_name);
                unlink(path);
            }
        }
        closedir(dp);
    }
    char path[1100];
    snprintf(path, sizeof path, "%s/flexode.pvd", v->dir);
    if (!(v->pvd = fopen(path, "w"))) {
        fx_errf(err, FX_EIO, "--vtk: %s: cannot write (%s)", path, strerror(errno));
        free(v);
        return NULL;
    }
    fprintf(v->pvd, "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n");
    return v;
}

int fx_vtk_write(fx_vtk *v, const fx_world *w, fx_err *err)
{
    for (int i = 0; i < NPART; i++) piece_free(&v->p[i]);
    for (int i = 0; i < w->nbodies; i++) body_shape(&v->p[PART_BODIES], w->bodies[i], i);
    fx_draw d = {.ctx = v, .polyline = cb_polyline, .strip = cb_strip, .mesh = cb_mesh, .point_data = cb_point_data};
    for (int i = 0; i < w->nelems; i++) {
        const fx_elem *e = w->elems[i];
        if (!e->ops->draw) continue;
        v->cur = e;
        e->ops->draw(e, &d);
    }
    /* bodies always; an element part when an element of its kind exists (so
     * every step has the same parts: the panels part stays, empty, after the
     * panels broke off) */
    int present[NPART] = {1, 0, 0, 0};
    for (int i = 0; i < w->nelems; i++) {
        const char *k = w->elems[i]->ops->kind;
        if (!strcmp(k, "modal_appendage")) present[PART_PANELS] = 1;
        else if (!strncmp(k, "tether", 6)) present[PART_TETHERS] = 1;
        else if (!strcmp(k, "membrane")) present[PART_MEMBRANE] = 1;
    }
    int rc = FX_OK;
    for (int i = 0; i < NPART && !rc; i++) {
        if (v->p[i].oom) rc = fx_errf(err, FX_ENOMEM, "--vtk: out of memory");
        else if (present[i]) rc = write_piece(v, i, w, err);
    }
    fflush(v->pvd);
    v->step++;
    return rc;
}

int fx_vtk_close(fx_vtk *v, fx_err *err)
{
    if (!v) return FX_OK;
    int rc = FX_OK;
    fprintf(v->pvd, "  </Collection>\n</VTKFile>\n");
    if (fclose(v->pvd)) rc = fx_errf(err, FX_EIO, "--vtk: %s/flexode.pvd: cannot write (%s)", v->dir, strerror(errno));
    for (int i = 0; i < NPART; i++) piece_free(&v->p[i]);
    free(v);
    return rc;
}
