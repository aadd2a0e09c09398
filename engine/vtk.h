/* engine/vtk.h — ParaView output (--vtk): a .pvd time series of VTK XML
 * PolyData (.vtp) files in OUT/vtk/, one set per sample of the run loop.
 *
 * Per sample k (time t_k), up to four parts, each its own file:
 *   bodies_%06d.vtp    every rigid body as its shape (box, sphere, cylinder,
 *                      capsule; a frame as its bars' boxes; a body with box
 *                      geoms of another shape as those boxes; a vertex when
 *                      it has none), world frame, m; cell data
 *                      "body" (index in the world), field "names" (body names)
 *   panels_%06d.vtp    every attached panel as its deformed strip (quads);
 *                      point data "deflection" (m, along the panel's bending
 *                      direction, from the element's fx_draw point_data)
 *   tethers_%06d.vtp   every tether as a polyline (its current shape); cell
 *                      data "tension" (N, at end b: the timeseries' tension),
 *                      "tension_a" (N, at end a), "slack" (0/1)
 *   membrane_%06d.vtp  a membrane as a quad mesh (a string: a polyline);
 *                      point data "displacement" (m, world vector from the flat
 *                      position) and "contact_pressure" (Pa)
 * vtk/flexode.pvd lists them: <DataSet timestep="t_k" part="p" file=...>.
 * ASCII, every coordinate with 17 significant digits: same run, same bytes.
 * The .pvd is completed on close; every line of it before is valid as
 * soon as the step is written, so a run that fails keeps what it wrote
 * (ParaView needs the closing tags: fx_vtk_close writes them on failure too). */
#ifndef FX_VTK_H
#define FX_VTK_H

#include "world.h"

typedef struct fx_vtk fx_vtk;

/* Creates out_dir/vtk/ (removing the .vtp files of an earlier run). */
fx_vtk *fx_vtk_open(const char *out_dir, fx_err *err);
/* Writes the world's current state as the next time step. FX_EIO naming the file. */
int fx_vtk_write(fx_vtk *v, const fx_world *w, fx_err *err);
/* Closes the .pvd and frees v (NULL is fine). */
int fx_vtk_close(fx_vtk *v, fx_err *err);

#endif
