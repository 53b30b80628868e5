/* mpirun -np 2 umbra tables gives the same bytes as one process (built and
 * registered only with the mpi feature). */
#include <string.h>

#include <glib.h>
#include <glib/gstdio.h>

#include "testutil.h"

static char *run(char **argv)
{
	int status;
	char *err = NULL, *out = NULL, *top = umb_test_src_path(".");
	GError *ge = NULL;
	if (!g_spawn_sync(top, argv, NULL, G_SPAWN_SEARCH_PATH, NULL, NULL, &out, &err, &status, &ge))
		g_error("cannot run %s: %s", argv[0], ge->message);
	if (!g_spawn_check_wait_status(status, NULL))
		g_error("%s failed: %s", argv[0], err);
	g_free(err);
	g_free(top);
	return out;
}

static void test_two_ranks(void)
{
	char *mpirun = g_find_program_in_path("mpirun");
	if (!mpirun) {
		g_test_skip("mpirun not found");
		return;
	}
	char *dir = g_dir_make_tmp("umbra-mpi-XXXXXX", NULL);
	char *a = g_build_filename(dir, "one.utab", NULL), *b = g_build_filename(dir, "mpi.utab", NULL);
	const char *exe = umb_test_exe();
	char *one[] = { (char *)exe, "tables", "meshes/nasa42/Cubesat_3U.obj", "--materials",
			"meshes/nasa42/Cubesat.materials.ini", "--kind", "srp", "--step-deg", "30",
			"--rays-across", "50", "--quiet", "-o", a, NULL };
	char *mpi[] = { mpirun, "-np", "2", "--oversubscribe", (char *)exe, "tables",
			"meshes/nasa42/Cubesat_3U.obj", "--materials", "meshes/nasa42/Cubesat.materials.ini",
			"--kind", "srp", "--step-deg", "30", "--rays-across", "50", "-o", b, NULL };
	g_free(run(one));
	/* one summary line, from rank 0, for the whole table: the ranks shared the work
	 * (two unconnected processes would each print one) */
	char *out = run(mpi);
	g_assert_nonnull(strstr(out, "84 directions on 2 MPI ranks"));
	g_assert_null(strstr(strstr(out, "umbra tables:") + 1, "umbra tables:"));
	g_free(out);
	char *x, *y;
	gsize nx, ny;
	g_assert_true(g_file_get_contents(a, &x, &nx, NULL));
	g_assert_true(g_file_get_contents(b, &y, &ny, NULL));
	g_assert_cmpuint(nx, ==, ny);
	g_assert_true(memcmp(x, y, nx) == 0);
	g_unlink(a);
	g_unlink(b);
	g_rmdir(dir);
	g_free(x);
	g_free(y);
	g_free(a);
	g_free(b);
	g_free(dir);
	g_free(mpirun);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/tables/mpi/two-ranks", test_two_ranks);
	return g_test_run();
}
