/* libFuzzer harness: the HWM93 coefficient-file reader (umb_hwm93_load) and,
 * when a file is accepted, the wind at a few points of each altitude regime
 * (the reader's checks must leave no coefficient set the evaluator cannot
 * take: any value is finite, nodes descending). */
#include "fuzz_util.h"
#include "umbra/hwm93.h"

#include <math.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	const char *path = fuzz_file("hwm93.txt", data, size);
	struct umb_hwm93 *m = NULL;
	struct umb_err err = { 0 };
	if (umb_hwm93_load(path, &m, &err) == UMB_OK) {
		const double alts[] = { 0, 50, 99.9, 100, 150, 200, 400 };
		for (size_t i = 0; i < sizeof alts / sizeof alts[0]; i++) {
			struct umb_hwm93_in in = { 172, 29000, alts[i], 60, -70, 16, 150, 150, 40 };
			struct umb_hwm93_out o;
			if (umb_hwm93_check(&in, &err) != UMB_OK)
				abort();
			umb_hwm93_wind(m, &in, &o);
		}
		umb_hwm93_free(m);
	}
	unlink(path);
	return 0;
}
