/* libFuzzer harness: the JB2008 index readers (SOLFSMY.TXT and DTCFILE.TXT
 * layouts) and the lagged look-up.  The first byte picks the reader (even:
 * SOLFSMY, odd: DTCFILE); the rest is the file. */
#include "fuzz_util.h"
#include "umbra/jb2008.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct umb_err err = { 0 };
	if (size < 1)
		return 0;
	char *text = malloc(size);
	if (!text)
		abort();
	memcpy(text, data + 1, size - 1);
	text[size - 1] = '\0';
	struct umb_jb2008_indices in = { 0 };
	int a, b;
	if (data[0] % 2 == 0) {
		struct umb_jb2008_sol *sol = NULL;
		if (umb_jb2008_sol_parse(text, "fuzz-solfsmy", &sol, &err) == UMB_OK) {
			umb_jb2008_sol_span(sol, &a, &b);
			for (double d = a - 1.0; d <= b + 1.0; d += 0.37)
				umb_jb2008_indices_at(sol, NULL, d, &in, &err);
			umb_jb2008_sol_free(sol);
		}
	} else {
		struct umb_jb2008_sol *sol = NULL;
		struct umb_jb2008_dtc *dtc = NULL;
		/* a SOLFSMY span wide enough for any DTC day the fuzzer makes */
		static const char sol_text[] =
			"  2024   1   2460311.0  100.0 100.0 100.0 100.0 100.0 100.0 100.0 100.0 1111\n"
			"  2024   2   2460312.0  100.0 100.0 100.0 100.0 100.0 100.0 100.0 100.0 1111\n"
			"  2024   3   2460313.0  100.0 100.0 100.0 100.0 100.0 100.0 100.0 100.0 1111\n"
			"  2024   4   2460314.0  100.0 100.0 100.0 100.0 100.0 100.0 100.0 100.0 1111\n"
			"  2024   5   2460315.0  100.0 100.0 100.0 100.0 100.0 100.0 100.0 100.0 1111\n"
			"  2024   6   2460316.0  100.0 100.0 100.0 100.0 100.0 100.0 100.0 100.0 1111\n"
			"  2024   7   2460317.0  100.0 100.0 100.0 100.0 100.0 100.0 100.0 100.0 1111\n"
			"  2024   8   2460318.0  100.0 100.0 100.0 100.0 100.0 100.0 100.0 100.0 1111\n";
		if (umb_jb2008_sol_parse(sol_text, "fuzz-sol", &sol, &err) != UMB_OK)
			abort();
		if (umb_jb2008_dtc_parse(text, "fuzz-dtc", &dtc, &err) == UMB_OK) {
			umb_jb2008_dtc_span(dtc, &a, &b);
			for (double d = a - 1.0; d <= b + 1.0 && d < a + 40.0; d += 0.0417)
				umb_jb2008_indices_at(sol, dtc, d, &in, &err);
			umb_jb2008_dtc_free(dtc);
		}
		umb_jb2008_sol_free(sol);
	}
	free(text);
	return 0;
}
