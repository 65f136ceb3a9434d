/* gen_jobs: writes the job-scaling scene of make bench to standard output.
 *
 *   bench_gen_jobs NJOBS [MAXSAMPLES] > scene.json
 *
 * The scene holds one inline mesh, a GRID x GRID grid of quadrilaterals
 * ((GRID+1)^2 vertices, about 6 MB of JSON), one object that names it, a
 * material, a light and a camera looking down at the grid. Its NJOBS jobs
 * differ only in "set": {"render.samples": K}, K cycling through
 * 1..MAXSAMPLES (default 1), so a scene of 40 jobs holds the same geometry
 * as a scene of one: with K always 1 every job draws the same frame, and
 * whatever a job costs beyond its frame shows as the difference between the
 * two; larger K adds the cost of supersampling. Job i writes
 * out/jN-i.png (relative to the current directory, as outputs are), so
 * scenes of different job counts rendered in one directory do not collide. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define GRID 300        /* quads per side: 90,000 quads */
#define EXTENT 3.0      /* the grid spans [-EXTENT, EXTENT] in x and z */

/* Index of the vertex in column i (along x) and row j (along z). */
static long vertex(int i, int j)
{
    return (long)j * (GRID + 1) + i;
}

/* One vertex per line. The height is a gentle wave, so that the grid is not
 * one flat colour and its coordinates are not all short numbers. */
static void write_positions(FILE *fp)
{
    int i, j;
    for (j = 0; j <= GRID; j++) {
        double z = -EXTENT + 2 * EXTENT * j / GRID;
        for (i = 0; i <= GRID; i++) {
            double x = -EXTENT + 2 * EXTENT * i / GRID;
            double y = 0.3 * sin(2 * x) * cos(1.5 * z);
            fprintf(fp, "      [%.4f, %.4f, %.4f]%s\n", x, y, z,
                    i == GRID && j == GRID ? "" : ",");
        }
    }
}

/* Corners counter-clockwise seen from +Y, so that every quad faces the
 * camera above the grid and none is culled. */
static void write_faces(FILE *fp)
{
    int i, j;
    for (j = 0; j < GRID; j++)
        for (i = 0; i < GRID; i++)
            fprintf(fp, "      [%ld, %ld, %ld, %ld]%s\n", vertex(i, j), vertex(i, j + 1),
                    vertex(i + 1, j + 1), vertex(i + 1, j),
                    i == GRID - 1 && j == GRID - 1 ? "" : ",");
}

static void write_jobs(FILE *fp, int njobs, int maxsamples)
{
    int k;
    fputs("  \"jobs\": [\n", fp);
    for (k = 0; k < njobs; k++)
        fprintf(fp, "    {\"output\": \"out/j%d-%02d.png\", \"set\": {\"render.samples\": %d}}%s\n",
                njobs, k + 1, k % maxsamples + 1, k == njobs - 1 ? "" : ",");
    fputs("  ]\n", fp);
}

int main(int argc, char **argv)
{
    int njobs = argc >= 2 && argc <= 3 ? atoi(argv[1]) : 0;
    int maxsamples = argc == 3 ? atoi(argv[2]) : 1;
    if (njobs < 1 || maxsamples < 1 || maxsamples > 8) {
        fprintf(stderr, "usage: bench_gen_jobs NJOBS [MAXSAMPLES 1..8] > scene.json\n");
        return 2;
    }
    fputs("{\n"
          "  \"render\": {\"width\": 64, \"height\": 64, \"background\": [0.05, 0.05, 0.07]},\n"
          "  \"camera\": {\"position\": [0, 5, 6], \"target\": [0, 0, 0], \"fov\": 45},\n"
          "  \"ambient\": 0.1,\n"
          "  \"materials\": {\n"
          "    \"ground\": {\"diffuse\": [0.35, 0.55, 0.3], \"specular\": 0.3, \"shininess\": 20}\n"
          "  },\n"
          "  \"lights\": [{\"type\": \"directional\", \"direction\": [-0.4, -1, -0.3]}],\n"
          "  \"meshes\": {\n"
          "    \"grid\": {\n"
          "      \"positions\": [\n",
          stdout);
    write_positions(stdout);
    fputs("      ],\n"
          "      \"faces\": [\n",
          stdout);
    write_faces(stdout);
    fputs("      ]\n"
          "    }\n"
          "  },\n"
          "  \"objects\": [{\"mesh\": \"grid\", \"material\": \"ground\"}],\n",
          stdout);
    write_jobs(stdout, njobs, maxsamples);
    fputs("}\n", stdout);
    /* A full disk must not leave a truncated scene that looks complete. */
    if (fflush(stdout) != 0 || ferror(stdout)) {
        perror("bench_gen_jobs");
        return 1;
    }
    return 0;
}
