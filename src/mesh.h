/* Meshes: polygons over shared vertices, primitives, importers and vertex
 * normals (mesh_). */
#ifndef SL_MESH_H
#define SL_MESH_H

#include <stddef.h>
#include <stdint.h>
#include "scanlit.h"
#include "vec.h"

/* Face f has the corners index[mesh_first(m, f) .. mesh_first(m, f+1)-1];
 * one index per corner, shared by position, normal and uv. nrm and uv are
 * NULL when the mesh has none, face_start when it holds triangles alone
 * (mesh_pack). A mesh owns all its arrays. */
typedef struct mesh {
    uint32_t nverts;
    vec3 *pos;
    vec3 *nrm;
    vec2 *uv;
    uint32_t nfaces;
    uint32_t *face_start; /* nfaces + 1 entries, or NULL: face f is 3f.. */
    uint32_t *index;
} mesh;

/* The first corner of face f (f = nfaces: the number of corners). */
static inline uint32_t mesh_first(const mesh *m, uint32_t f)
{
    return m->face_start ? m->face_start[f] : 3 * f;
}

void mesh_free(mesh *m);

/* Frees face_start when every face is a triangle, a quarter of such a
 * mesh's face memory (a million-face mesh file: 4 MB). */
void mesh_pack(mesh *m);

/* Checks before a mesh file's arrays are made that the memory budget has
 * room for nverts vertices and nfaces faces of ncorners corners, with
 * what a reader needs besides (mem_afford). Returns 0, or -1 with err
 * filled for path. */
int mesh_afford(const char *path, double nverts, double nfaces, double ncorners,
                sl_error *err);

/* Allocates a mesh of nverts vertices (with normal and uv arrays when asked)
 * and nfaces faces of ncorners corners in all; face_start[nfaces] is set to
 * ncorners. Returns 0, or -1 leaving m empty. */
int mesh_alloc(mesh *m, uint32_t nverts, uint32_t nfaces, uint32_t ncorners,
               int with_normals, int with_uvs);

/* Checks indices, corner counts and finite coordinates. file names the
 * mesh in the message. Returns 0, or -1 with err filled. */
int mesh_validate(const mesh *m, const char *file, sl_error *err);

/* Gives a mesh without normals the area-weighted average of its adjacent
 * face normals, splitting vertices where adjacent faces differ by more than
 * smooth_angle degrees; the face normals on up to threads threads (the
 * normals are the same on any number). Returns 0, or -1 (out of memory)
 * leaving m as it was. */
int mesh_compute_normals(mesh *m, float smooth_angle, int threads);

/* The geometric (Newell) normal of the polygon pos[idx[0]] ..
 * pos[idx[n-1]], not normalised: its length is twice the polygon's area. */
vec3 mesh_newell(const vec3 *pos, const uint32_t *idx, uint32_t n);

/* The Newell normal of face f. */
vec3 mesh_face_normal(const mesh *m, uint32_t f);

/* Primitives, with normals and uvs. Parameters are validated by the
 * caller. Each returns 0, or -1 (out of memory) leaving m empty. */
int mesh_sphere(mesh *m, float radius, int segments, int rings);
int mesh_icosphere(mesh *m, float radius, int subdivisions);
int mesh_cube(mesh *m, vec3 size);
int mesh_plane(mesh *m, float w, float d, int nx, int nz);
int mesh_cylinder(mesh *m, float radius, float height, int segments, int caps);
int mesh_cone(mesh *m, float radius, float height, int segments, int caps);
int mesh_torus(mesh *m, float major, float minor, int segments, int rings);

/* Loads an OBJ or PLY file (chosen by content and extension), a large OBJ
 * file on up to threads threads (the mesh is the same on any number).
 * Errors name path and the line (or byte offset for binary PLY). Returns
 * 0, or -1 with err filled and m empty. */
int mesh_load_file(mesh *m, const char *path, int threads, sl_error *err);

#endif
