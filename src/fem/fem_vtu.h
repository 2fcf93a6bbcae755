/* VTK XML unstructured-grid (.vtu) output that ParaView opens: the model's nodes and its
 * shell, beam and point cells, with any number of point fields (displacement, rotation,
 * one field per mode shape...) and cell fields (von Mises stress...). ASCII, written
 * through fh_outfile so a failed run leaves no half file. */
#ifndef FEM_VTU_H
#define FEM_VTU_H
#include "fem/fem_model.h"

typedef struct fem_vtu_field {
    const char *name;
    int ncomp;              /* 1 (scalar), 3 (vector) or 6 (symmetric tensor xx yy zz xy yz xz, as ParaView reads it) */
    const double *data;     /* ncomp values per node (point field) or per element (cell field) */
} fem_vtu_field;

int fem_vtu_write(const char *path, const fem_model *m,
                  const fem_vtu_field *point_fields, int npoint,
                  const fem_vtu_field *cell_fields, int ncell, fh_error *err);
/* The same with field data, values about the whole data set (a mode's frequency): each
 * field_data[i] is an array of ncomp numbers, written as that many one-value tuples. */
int fem_vtu_write_fd(const char *path, const fem_model *m,
                     const fem_vtu_field *point_fields, int npoint,
                     const fem_vtu_field *cell_fields, int ncell,
                     const fem_vtu_field *field_data, int nfield, fh_error *err);

/* Several files of one model (a mode each): the text that does not change between them is
 * formatted once. fem_vtu_mesh_new formats the model's ids, points and cells;
 * fem_vtu_field_text a field's lines (checked finite; *text malloc'd, the caller frees it).
 * fem_vtu_write_mesh writes what fem_vtu_write_fd writes with these point fields and no cell
 * field, byte for byte, from them: point field i's lines are text[i] (its data unread). */
typedef struct fem_vtu_mesh fem_vtu_mesh;
fem_vtu_mesh *fem_vtu_mesh_new(const fem_model *m);   /* NULL: out of memory */
void fem_vtu_mesh_free(fem_vtu_mesh *t);
int fem_vtu_field_text(const fem_vtu_field *f, int count, char **text, fh_error *err);
int fem_vtu_write_mesh(const char *path, const fem_model *m, const fem_vtu_mesh *t,
                       const fem_vtu_field *point_fields, const char *const *text, int npoint,
                       const fem_vtu_field *field_data, int nfield, fh_error *err);
#endif
