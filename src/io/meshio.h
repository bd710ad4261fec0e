/* meshio.h - triangle mesh files: PLY (binary little endian) and STL (binary).
 *
 * Layer: io.  meshio_write() picks the format by the name's ending (.ply or
 * .stl, any case) and writes through AFile (atomic: a failed write leaves
 * the old file).  PLY keeps the shared vertices, the vertex normals
 * (nx, ny, nz) when the mesh has them, and the triangles as
 * "vertex_indices" lists (uchar count, int indices) -- what MeshLab,
 * ParaView, Blender and VTK's vtkPLYReader read.  STL has no shared
 * vertices: each triangle is written with its face normal (from the
 * winding, counter-clockwise = outward) and its three corners.
 * Coordinates are the mesh's (patient mm, RAS+ for isosurfaces).
 */
#ifndef ANAMICA_MESHIO_H
#define ANAMICA_MESHIO_H

#include "../core/err.h"
#include "../core/mesh.h"

/* ERR_USAGE for another ending, ERR_IO when writing fails. */
int meshio_write(const char *path, const Mesh *m, Err *e);

int meshio_write_ply(const char *path, const Mesh *m, Err *e);
int meshio_write_stl(const char *path, const Mesh *m, Err *e);

#endif
