/* Umbra Studio under a real pointer: the test moves the X pointer and presses
 * its buttons through XTest (xdotool) on its own Xvfb, the way a person's
 * mouse reaches the window, and compares the camera, the picked facet and
 * the selection in the state dump with what the view's mouse bindings must
 * give (gui/studio-view.c, gui/studio-window.c):
 *
 *   left drag of dx pixels      orbit: eye direction turned about the
 *                               screen-up axis by -0.008 dx rad
 *   middle drag of (dx, dy)     pan: target moved by -(dx right - dy up) m/px,
 *                               m/px = 2 R / (zoom * shorter side of the view)
 *   wheel up one notch          zoom x 1.15
 *   left click on a facet       that facet picked and selected
 *   Ctrl + left drag            box selection of the facets seen there
 *
 * Studio runs in the background with wait-file=PATH steps: it waits until
 * the test has sent the input and made the file, then writes the next state.
 * Tolerances: the camera is computed in double precision from integer pixel
 * deltas, so 1e-9 only allows for the order of the floating-point operations.
 * A pointer event that never reaches the GL view (the HUD overlay bug of
 * issue 13) leaves the camera and the selection unchanged, and fails. */
#include <glib/gstdio.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/wait.h>

#include "studio-harness.h"
#include "testutil.h"

static void vec3(JsonNode *st, const char *jpath, double v[3])
{
	for (int i = 0; i < 3; i++) {
		char *p = g_strdup_printf("%s[%d]", jpath, i);
		v[i] = studio_state_dbl(st, p);
		g_free(p);
	}
}

static void cross(const double a[3], const double b[3], double c[3])
{
	c[0] = a[1] * b[2] - a[2] * b[1];
	c[1] = a[2] * b[0] - a[0] * b[2];
	c[2] = a[0] * b[1] - a[1] * b[0];
}

/* Screen position (root pixels) of view pixel (vx, vy) of the GL view. */
static void screen_of_view(JsonNode *st, double vx, double vy, char x[16], char y[16])
{
	snprintf(x, 16, "%d", (int)(studio_state_int(st, "$.view.root_x") + studio_state_int(st, "$.view.x") + lround(vx)));
	snprintf(y, 16, "%d", (int)(studio_state_int(st, "$.view.root_y") + studio_state_int(st, "$.view.y") + lround(vy)));
}

static void touch(const char *path)
{
	g_assert_true(g_file_set_contents(path, "", 0, NULL));
}

static void test_pointer(gconstpointer data)
{
	const struct studio_ctx *c = data;
	SKIP_IF_NEEDED(c);
	char *xdt = g_find_program_in_path("xdotool");
	if (!xdt) {
		g_test_skip("xdotool not found (install xdotool to drive the pointer)");
		return;
	}
	g_free(xdt);
	enum { N = 7 };
	char *j[N], *g[N], *ja[N], *ga[N];
	for (int i = 0; i < N; i++) {
		char n[32];
		snprintf(n, sizeof n, "pt-%d.json", i);
		j[i] = studio_tmp_path(c, n);
		ja[i] = g_strconcat("state=", j[i], NULL);
		snprintf(n, sizeof n, "pt-go-%d", i);
		g[i] = studio_tmp_path(c, n);
		ga[i] = g_strconcat("wait-file=", g[i], NULL);
	}
	char *shot = studio_tmp_path(c, "pt.png");
	const char *argv[] = { "--open", "meshes/generated/sat.obj", "--view", "shaded", "--probe", "2:0",
			       "--action", ja[0], "--action", ga[1], "--action", ja[1],
			       "--action", ga[2], "--action", ja[2],
			       "--action", ga[3], "--action", ja[3],
			       "--action", "view=six", "--action", "frame", "--action", ja[4],
			       "--action", ga[4], "--action", ja[5],
			       "--action", "view-axis=+x", "--action", ja[6],
			       "--action", ga[5], "--screenshot", shot, "--state", j[0], "--quit", NULL };
	GPid pid = studio_spawn(c, argv, NULL);

	/* 1. left drag 100 px to the right in the shaded view: orbit by -0.8 rad about up */
	studio_wait_for_file(pid, j[0]);
	JsonNode *s0 = studio_state_load(j[0]);
	double W = (double)studio_state_int(s0, "$.view.width"), H = (double)studio_state_int(s0, "$.view.height");
	char x0[16], y0[16], x1[16], y1[16];
	screen_of_view(s0, W / 2, H / 2, x0, y0);
	screen_of_view(s0, W / 2 + 100, H / 2, x1, y1);
	studio_xdotool(c, (const char *[]){ "mousemove", x0, y0, "mousedown", "1", "mousemove", x1, y1,
					    "mouseup", "1", NULL });
	touch(g[1]);
	studio_wait_for_file(pid, j[1]);
	JsonNode *s1 = studio_state_load(j[1]);
	double e0[3], u0[3], e1[3], u1[3];
	vec3(s0, "$.camera.eye_dir", e0);
	vec3(s0, "$.camera.up", u0);
	vec3(s1, "$.camera.eye_dir", e1);
	vec3(s1, "$.camera.up", u1);
	/* Rodrigues: e0 turned about u0 (perpendicular to it) by a = -0.8 rad */
	double a = -0.008 * 100, ux[3], want[3];
	cross(u0, e0, ux);
	for (int i = 0; i < 3; i++) {
		want[i] = e0[i] * cos(a) + ux[i] * sin(a);
		umb_assert_abs(e1[i], want[i], 1e-9, "eye direction after a 100 px left drag");
		umb_assert_abs(u1[i], u0[i], 1e-9, "screen-up after a horizontal left drag");
	}
	umb_assert_abs(studio_state_dbl(s1, "$.camera.zoom"), studio_state_dbl(s0, "$.camera.zoom"), 0,
		       "zoom after an orbit");

	/* 2. middle drag by (60, -40) px: pan */
	screen_of_view(s1, W / 2, H / 2, x0, y0);
	screen_of_view(s1, W / 2 + 60, H / 2 - 40, x1, y1);
	studio_xdotool(c, (const char *[]){ "mousemove", x0, y0, "mousedown", "2", "mousemove", x1, y1,
					    "mouseup", "2", NULL });
	touch(g[2]);
	studio_wait_for_file(pid, j[2]);
	JsonNode *s2 = studio_state_load(j[2]);
	double t1[3], t2[3], right[3];
	vec3(s1, "$.camera.target_m", t1);
	vec3(s2, "$.camera.target_m", t2);
	cross(u1, e1, right);
	double rn = sqrt(right[0] * right[0] + right[1] * right[1] + right[2] * right[2]);
	double mpp = 2 * studio_state_dbl(s1, "$.camera.radius_m") / (studio_state_dbl(s1, "$.camera.zoom") * fmin(W, H));
	for (int i = 0; i < 3; i++)
		umb_assert_abs(t2[i], t1[i] - (60 * right[i] / rn + 40 * u1[i]) * mpp, 1e-9,
			       "target after a (60, -40) px middle drag");

	/* 3. two wheel notches up over the view: zoom x 1.15^2 */
	studio_xdotool(c, (const char *[]){ "mousemove", x0, y0, "click", "4", "click", "4", NULL });
	touch(g[3]);
	studio_wait_for_file(pid, j[3]);
	JsonNode *s3 = studio_state_load(j[3]);
	umb_assert_rel(studio_state_dbl(s3, "$.camera.zoom"), studio_state_dbl(s2, "$.camera.zoom") * 1.15 * 1.15,
		       1e-12, "zoom after two wheel notches");

	/* 4. click on the centroid of facet 2 in the "Sun from +X" panel */
	studio_wait_for_file(pid, j[4]);
	JsonNode *s4 = studio_state_load(j[4]);
	g_assert_cmpint(studio_state_int(s4, "$.model.probe.panel"), ==, 0);
	snprintf(x0, sizeof x0, "%d", (int)(studio_state_int(s4, "$.view.root_x") + studio_state_int(s4, "$.model.probe.x")));
	snprintf(y0, sizeof y0, "%d", (int)(studio_state_int(s4, "$.view.root_y") + studio_state_int(s4, "$.model.probe.y")));
	g_assert_cmpint(studio_state_int(s4, "$.model.picked"), ==, -1);
	studio_xdotool(c, (const char *[]){ "mousemove", x0, y0, "click", "1", NULL });
	touch(g[4]);
	studio_wait_for_file(pid, j[5]);
	JsonNode *s5 = studio_state_load(j[5]);
	g_assert_cmpint(studio_state_int(s5, "$.model.picked"), ==, 2);
	char *sel = studio_state_list(s5, "$.model.selection");
	g_assert_cmpstr(sel, ==, "2");
	g_free(sel);

	/* 5. Ctrl + left drag over the whole view seen along +x (the six panels
	 * share one oblique camera since the check images show the Fig. 4 face):
	 * the facets seen from +X, as select-box in test-studio's box-select */
	studio_wait_for_file(pid, j[6]);
	screen_of_view(s5, 10, 40, x0, y0);
	screen_of_view(s5, W - 10, H - 10, x1, y1);
	studio_xdotool(c, (const char *[]){ "keydown", "ctrl", "mousemove", x0, y0, "mousedown", "1",
					    "mousemove", x1, y1, "mouseup", "1", "keyup", "ctrl", NULL });
	g_assert_true(g_remove(j[0]) == 0);
	touch(g[5]);
	g_assert_cmpint(studio_wait(pid), ==, 0);
	JsonNode *s6 = studio_state_load(j[0]);
	sel = studio_state_list(s6, "$.model.selection");
	g_assert_cmpstr(sel, ==, "2, 3, 14, 15, 26, 27");
	g_free(sel);
	g_assert_cmpint(studio_state_int(s6, "$.errors"), ==, 0);

	for (JsonNode **p = (JsonNode *[]){ s0, s1, s2, s3, s4, s5, s6, NULL }; *p; p++)
		json_node_unref(*p);
	for (int i = 0; i < N; i++) {
		g_free(j[i]);
		g_free(g[i]);
		g_free(ja[i]);
		g_free(ga[i]);
	}
	g_free(shot);
}

/* The keyboard, as a person types: a material name typed into the side
 * panel's box and Enter assigns it to the selected facets (Enter did
 * nothing: only the Assign button did; and the window-wide F shortcut of
 * Fit ate the letter: "gold_foil" arrived as "gold_oil"); F in the view
 * still fits; Ctrl+W with that edit not saved
 * asks, Escape (Cancel) keeps the window and the edit, Ctrl+W again and
 * Alt+D (Discard edits) closes it (before, Ctrl+W did nothing and the
 * window manager's close button dropped the edit without a word). */
static void test_keyboard(gconstpointer data)
{
	const struct studio_ctx *c = data;
	SKIP_IF_NEEDED(c);
	char *xdt = g_find_program_in_path("xdotool");
	if (!xdt) {
		g_test_skip("xdotool not found (install xdotool to drive the keyboard)");
		return;
	}
	g_free(xdt);
	enum { N = 5 };
	char *j[N], *g[N], *ja[N], *ga[N];
	for (int i = 0; i < N; i++) {
		char n[32];
		snprintf(n, sizeof n, "kb-%d.json", i);
		j[i] = studio_tmp_path(c, n);
		ja[i] = g_strconcat("state=", j[i], NULL);
		snprintf(n, sizeof n, "kb-go-%d", i);
		g[i] = studio_tmp_path(c, n);
		ga[i] = g_strconcat("wait-file=", g[i], NULL);
	}
	char *jk = studio_tmp_path(c, "kb-typing.json"), *gk = studio_tmp_path(c, "kb-go-typing");
	char *jka = g_strconcat("state=", jk, NULL), *gka = g_strconcat("wait-file=", gk, NULL);
	const char *argv[] = { "--open", "meshes/generated/sat.obj", "--probe", "0", "--action", "select=0,1",
			       "--action", "frame", "--action", ja[0], "--action", gka, "--action", jka,
			       "--action", ga[1], "--action", ja[1],
			       "--action", ga[2], "--action", ja[2], "--action", ga[3], "--action", ja[3],
			       "--action", ga[4], "--action", ja[4], NULL };
	GPid pid = studio_spawn(c, argv, NULL);
	g_assert_true(studio_wait_for_file(pid, j[0]));
	JsonNode *s0 = studio_state_load(j[0]);
	char x[16], y[16];
	snprintf(x, sizeof x, "%d", (int)(studio_state_int(s0, "$.view.root_x") + studio_state_int(s0, "$.controls.material_entry.x") +
					  studio_state_int(s0, "$.controls.material_entry.width") / 3));
	snprintf(y, sizeof y, "%d", (int)(studio_state_int(s0, "$.view.root_y") + studio_state_int(s0, "$.controls.material_entry.y") +
					  studio_state_int(s0, "$.controls.material_entry.height") / 2));
	char *mat = studio_state_str(s0, "$.model.probe.material");
	g_assert_cmpstr(mat, !=, "gold_foil");
	g_free(mat);
	/* 1. click into the material box, type a name, Enter */
	studio_xdotool(c, (const char *[]){ "mousemove", x, y, "click", "1", "type", "gold_foil", NULL });
	studio_xdotool(c, (const char *[]){ "key", "Return", NULL });
	/* still in the box: Escape and Ctrl+Z are the box's, not the window's
	 * select-none and Undo (they dropped the two selected facets and undid
	 * the assignment just made) */
	studio_xdotool(c, (const char *[]){ "key", "Escape", "key", "ctrl+z", NULL });
	touch(gk);
	g_assert_true(studio_wait_for_file(pid, jk));
	JsonNode *sk = studio_state_load(jk);
	mat = studio_state_str(sk, "$.model.probe.material");
	g_assert_cmpstr(mat, ==, "gold_foil");
	g_free(mat);
	g_assert_cmpint(studio_state_int(sk, "$.model.selected"), ==, 2);
	g_assert_cmpint(studio_state_int(sk, "$.model.undo"), ==, 1);
	json_node_unref(sk);
	g_free(jk);
	g_free(gk);
	g_free(jka);
	g_free(gka);
	/* then a click in the view (keyboard focus there), two wheel notches, F: fitted again */
	char vx[16], vy[16];
	snprintf(vx, sizeof vx, "%d", (int)(studio_state_int(s0, "$.view.root_x") + studio_state_int(s0, "$.view.x") + 20));
	snprintf(vy, sizeof vy, "%d", (int)(studio_state_int(s0, "$.view.root_y") + studio_state_int(s0, "$.view.y") + 60));
	studio_xdotool(c, (const char *[]){ "mousemove", vx, vy, "click", "1", "click", "4", "click", "4", "key", "f", NULL });
	touch(g[1]);
	g_assert_true(studio_wait_for_file(pid, j[1]));
	JsonNode *s1 = studio_state_load(j[1]);
	mat = studio_state_str(s1, "$.model.probe.material");
	g_assert_cmpstr(mat, ==, "gold_foil");
	g_free(mat);
	g_assert_cmpint(studio_state_int(s1, "$.model.dirty"), ==, 1);
	/* (the fit's zoom from the turned camera: rounding only; without F it is 1.15^2 more) */
	umb_assert_rel(studio_state_dbl(s1, "$.camera.zoom"), studio_state_dbl(s0, "$.camera.zoom"), 1e-12,
		       "zoom after two wheel notches and F (fit)");
	g_assert_cmpint(studio_state_int(s1, "$.questions"), ==, 0);
	/* 2. Ctrl+W: the question is up (the state is written while it waits) */
	studio_xdotool(c, (const char *[]){ "key", "ctrl+w", NULL });
	touch(g[2]);
	g_assert_true(studio_wait_for_file(pid, j[2]));
	JsonNode *s2 = studio_state_load(j[2]);
	g_assert_cmpint(studio_state_int(s2, "$.questions"), ==, 1);
	g_assert_cmpint(studio_state_int(s2, "$.question_open"), ==, 1);
	char *q = studio_state_str(s2, "$.last_question");
	g_assert_nonnull(strstr(q, "sat.obj has edits that are not saved"));
	g_free(q);
	/* 3. Escape: Cancel, the window and the edit stay */
	studio_xdotool(c, (const char *[]){ "key", "Escape", NULL });
	touch(g[3]);
	g_assert_true(studio_wait_for_file(pid, j[3]));
	JsonNode *s3 = studio_state_load(j[3]);
	g_assert_cmpint(studio_state_int(s3, "$.model.dirty"), ==, 1);
	g_assert_cmpint(studio_state_int(s3, "$.question_open"), ==, 0);
	/* 4. Ctrl+W, Alt+D (Discard edits): closed, exit 0, the last state never written */
	studio_xdotool(c, (const char *[]){ "mousemove", x, y, "key", "ctrl+w", NULL });
	int status = -1;
	for (int k = 0; k < 100 && !g_file_test(j[4], G_FILE_TEST_EXISTS); k++) {
		studio_xdotool(c, (const char *[]){ "key", "alt+d", NULL });
		if (waitpid(pid, &status, WNOHANG) == pid) {
			pid = 0;
			break;
		}
		g_usleep(100000); /* until the question is up: Alt+D before it does nothing */
	}
	g_assert_cmpint(pid, ==, 0); /* closed */
	g_assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
	g_assert_false(g_file_test(j[4], G_FILE_TEST_EXISTS));
	for (JsonNode **p = (JsonNode *[]){ s0, s1, s2, s3, NULL }; *p; p++)
		json_node_unref(*p);
	for (int i = 0; i < N; i++) {
		g_free(j[i]);
		g_free(g[i]);
		g_free(ja[i]);
		g_free(ga[i]);
	}
}

/* Ctrl+S and Enter save next to the mesh: the Save dialog starts in the
 * mesh's folder (it started in the folder Studio was run from, so the
 * conditioned mesh went there: here the source tree, not the copy opened). */
static void test_save_folder(gconstpointer data)
{
	const struct studio_ctx *c = data;
	SKIP_IF_NEEDED(c);
	char *xdt = g_find_program_in_path("xdotool");
	if (!xdt) {
		g_test_skip("xdotool not found (install xdotool to drive the keyboard)");
		return;
	}
	g_free(xdt);
	char *dir = studio_tmp_path(c, "save-here"), *mesh = g_build_filename(dir, "sat_flipped.obj", NULL),
	     *want = g_build_filename(dir, "sat_flipped-fixed.obj", NULL), *text = NULL;
	g_assert_cmpint(g_mkdir_with_parents(dir, 0755), ==, 0);
	gsize n = 0;
	char *src = umb_test_src_path("meshes/generated/sat_flipped.obj");
	g_assert_true(g_file_get_contents(src, &text, &n, NULL));
	g_free(src);
	g_assert_true(g_file_set_contents(mesh, text, (gssize)n, NULL));
	g_free(text);
	char *j0 = studio_tmp_path(c, "sv-0.json"), *go = studio_tmp_path(c, "sv-go"), *j1 = studio_tmp_path(c, "sv-1.json");
	char *a0 = g_strconcat("state=", j0, NULL), *ag = g_strconcat("wait-file=", go, NULL), *a1 = g_strconcat("state=", j1, NULL);
	const char *argv[] = { "--open", mesh, "--action", "flip=2,3", "--action", "frame", "--action", a0,
			       "--action", ag, "--action", a1, "--quit", NULL };
	GPid pid = studio_spawn(c, argv, NULL);
	g_assert_true(studio_wait_for_file(pid, j0));
	JsonNode *s0 = studio_state_load(j0);
	char x[16], y[16];
	snprintf(x, sizeof x, "%d", (int)(studio_state_int(s0, "$.view.root_x") + studio_state_int(s0, "$.view.x") + 40));
	snprintf(y, sizeof y, "%d", (int)(studio_state_int(s0, "$.view.root_y") + studio_state_int(s0, "$.view.y") + 40));
	studio_xdotool(c, (const char *[]){ "mousemove", x, y, "key", "ctrl+s", NULL });
	for (int k = 0; k < 100 && !g_file_test(want, G_FILE_TEST_EXISTS); k++) {
		g_usleep(100000); /* until the dialog is up: Enter before it does nothing in the view */
		studio_xdotool(c, (const char *[]){ "key", "Return", NULL });
	}
	g_assert_true(g_file_test(want, G_FILE_TEST_EXISTS));
	touch(go);
	g_assert_cmpint(studio_wait(pid), ==, 0);
	JsonNode *s1 = studio_state_load(j1);
	g_assert_cmpint(studio_state_int(s1, "$.model.dirty"), ==, 0);
	char *path = studio_state_str(s1, "$.model.path");
	g_assert_cmpstr(path, ==, want);
	g_free(path);
	json_node_unref(s0);
	json_node_unref(s1);
	for (char **p = (char *[]){ dir, mesh, want, j0, go, j1, a0, ag, a1, NULL }; *p; p++)
		g_free(*p);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	struct studio_ctx c;
	studio_ctx_init(&c);
	g_test_add_data_func("/studio/pointer/orbit-pan-wheel-pick-box", &c, test_pointer);
	g_test_add_data_func("/studio/pointer/keyboard-material-enter-close-question", &c, test_keyboard);
	g_test_add_data_func("/studio/pointer/save-dialog-in-mesh-folder", &c, test_save_folder);
	int rc = g_test_run();
	studio_ctx_finish(&c);
	return rc;
}
