/* Time scales through ERFA (see umbra/time.h). */
#include "umbra/time.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <erfa.h>

static const char *cal_err_text(int status)
{
	switch (status) {
	case -1: return "year out of range";
	case -2: return "month out of range (1-12)";
	case -3: return "day out of range for the month";
	case -4: return "hour out of range (0-23)";
	case -5: return "minute out of range (0-59)";
	case -6: return "second negative";
	}
	return "bad date";
}

double umb_time_tdb_tt(double tt1, double tt2)
{
	/* Kaplan (2005), USNO Circular 179, eq. 2.6 (Fairhead & Bretagnon 1990
	 * truncated): about 10 us, 1600-2200.  eraDtdb's full series costs 15 us
	 * a call, too much for a simulator step. */
	double t = ((tt1 - UMB_JD_J2000) + tt2) / 36525.0;
	return 0.001657 * sin(628.3076 * t + 6.2401) +
	       0.000022 * sin(575.3385 * t + 4.2970) +
	       0.000014 * sin(1256.6152 * t + 6.1969) +
	       0.000005 * sin(606.9777 * t + 4.0212) +
	       0.000005 * sin(52.9691 * t + 0.4444) +
	       0.000002 * sin(21.3299 * t + 5.5431) +
	       0.000010 * t * sin(628.3076 * t + 4.2490);
}

/* Fill every scale from a UTC two-part quasi-JD. */
static enum umb_status fill_from_utc(double u1, double u2, double dut1_s,
				     struct umb_time *t, struct umb_err *err)
{
	struct umb_time o;
	int s;

	o.utc[0] = u1;
	o.utc[1] = u2;
	o.dut1_s = dut1_s;
	s = eraUtctai(u1, u2, &o.tai[0], &o.tai[1]);
	if (s < 0)
		return umb_err_set(err, UMB_ERR_RANGE, "UTC date outside ERFA's range");
	o.utc_dubious = (s == 1);
	eraTaitt(o.tai[0], o.tai[1], &o.tt[0], &o.tt[1]);
	if (eraUtcut1(u1, u2, dut1_s, &o.ut1[0], &o.ut1[1]) < 0)
		return umb_err_set(err, UMB_ERR_RANGE, "UTC date outside ERFA's range (UT1)");
	eraTttdb(o.tt[0], o.tt[1], umb_time_tdb_tt(o.tt[0], o.tt[1]), &o.tdb[0], &o.tdb[1]);
	*t = o;
	return UMB_OK;
}

enum umb_status umb_time_from_utc(const struct umb_utc_cal *cal, double dut1_s,
				  struct umb_time *t, struct umb_err *err)
{
	double d1, d2;
	int s;

	if (!cal || !t)
		return umb_err_set(err, UMB_ERR_INVALID, "time: NULL argument");
	if (!isfinite(cal->second) || !isfinite(dut1_s))
		return umb_err_set(err, UMB_ERR_INVALID, "time: second or dUT1 is not finite");
	if (fabs(dut1_s) >= 1.0)
		return umb_err_set(err, UMB_ERR_RANGE, "time: |dUT1| = %g s must be below 1 s",
				   fabs(dut1_s));
	s = eraDtf2d("UTC", cal->year, cal->month, cal->day, cal->hour, cal->minute,
		     cal->second, &d1, &d2);
	if (s < 0)
		return umb_err_set(err, UMB_ERR_RANGE, "time: %04d-%02d-%02dT%02d:%02d:%g: %s",
				   cal->year, cal->month, cal->day, cal->hour, cal->minute,
				   cal->second, cal_err_text(s));
	if (s & 2)
		return umb_err_set(err, UMB_ERR_RANGE,
				   "time: %04d-%02d-%02dT%02d:%02d:%g: second beyond the end of "
				   "the minute (no leap second then)", cal->year, cal->month,
				   cal->day, cal->hour, cal->minute, cal->second);
	return fill_from_utc(d1, d2, dut1_s, t, err);
}

/* Read exactly n digits. */
static int read_digits(const char **p, int n, int *out)
{
	int v = 0;
	for (int i = 0; i < n; i++) {
		if (!isdigit((unsigned char)(*p)[i]))
			return -1;
		v = 10 * v + ((*p)[i] - '0');
	}
	*p += n;
	*out = v;
	return 0;
}

enum umb_status umb_time_parse_utc(const char *text, struct umb_utc_cal *cal,
				   struct umb_err *err)
{
	struct umb_utc_cal c = { 0 };
	const char *p = text;
	double jd0, jd1, dd1, dd2;
	int s;

	if (!text || !cal)
		return umb_err_set(err, UMB_ERR_INVALID, "time: NULL argument");
	if (read_digits(&p, 4, &c.year) || *p++ != '-' || read_digits(&p, 2, &c.month) ||
	    *p++ != '-' || read_digits(&p, 2, &c.day) || (*p != 'T' && *p != 't' && *p != ' '))
		goto bad;
	p++;
	if (read_digits(&p, 2, &c.hour) || *p++ != ':' || read_digits(&p, 2, &c.minute))
		goto bad;
	if (*p == ':') {
		int isec;
		p++;
		if (read_digits(&p, 2, &isec))
			goto bad;
		c.second = isec;
		if (*p == '.') {
			double scale = 0.1;
			p++;
			if (!isdigit((unsigned char)*p))
				goto bad;
			while (isdigit((unsigned char)*p)) {
				c.second += scale * (*p - '0');
				scale *= 0.1;
				p++;
			}
		}
	}
	if (*p == 'Z' || *p == 'z')
		p++;
	if (*p != '\0')
		goto bad;
	if (c.month < 1 || c.month > 12)
		return umb_err_set(err, UMB_ERR_RANGE, "time: '%s': month %d out of range (1-12)",
				   text, c.month);
	s = eraCal2jd(c.year, c.month, c.day, &jd0, &jd1);
	if (s)
		return umb_err_set(err, UMB_ERR_RANGE, "time: '%s': %s", text, cal_err_text(s));
	if (c.hour > 23)
		return umb_err_set(err, UMB_ERR_RANGE, "time: '%s': hour %d out of range (0-23)",
				   text, c.hour);
	if (c.minute > 59)
		return umb_err_set(err, UMB_ERR_RANGE, "time: '%s': minute %d out of range (0-59)",
				   text, c.minute);
	s = eraDtf2d("UTC", c.year, c.month, c.day, c.hour, c.minute, c.second, &dd1, &dd2);
	if (s < 0 || (s & 2))
		return umb_err_set(err, UMB_ERR_RANGE,
				   "time: '%s': second %g out of range (0 to below 60, or 61 "
				   "in a leap second)", text, c.second);
	*cal = c;
	return UMB_OK;
bad:
	return umb_err_set(err, UMB_ERR_PARSE,
			   "time: '%s' is not an ISO-8601 UTC date YYYY-MM-DDTHH:MM:SS[.fff][Z]",
			   text);
}

enum umb_status umb_time_from_tt(double tt1, double tt2, double dut1_s,
				 struct umb_time *t, struct umb_err *err)
{
	double tai1, tai2, u1, u2;

	if (!t)
		return umb_err_set(err, UMB_ERR_INVALID, "time: NULL argument");
	if (!isfinite(tt1) || !isfinite(tt2) || !isfinite(dut1_s))
		return umb_err_set(err, UMB_ERR_INVALID, "time: TT date or dUT1 is not finite");
	if (fabs(dut1_s) >= 1.0)
		return umb_err_set(err, UMB_ERR_RANGE, "time: |dUT1| = %g s must be below 1 s",
				   fabs(dut1_s));
	eraTttai(tt1, tt2, &tai1, &tai2);
	if (eraTaiutc(tai1, tai2, &u1, &u2) < 0)
		return umb_err_set(err, UMB_ERR_RANGE, "time: TT date outside ERFA's range");
	return fill_from_utc(u1, u2, dut1_s, t, err);
}

enum umb_status umb_time_add_seconds(struct umb_time *t, double dt_s, struct umb_err *err)
{
	double tt1, tt2, w;

	if (!t)
		return umb_err_set(err, UMB_ERR_INVALID, "time: NULL argument");
	if (!isfinite(dt_s))
		return umb_err_set(err, UMB_ERR_INVALID, "time: step is not finite");
	tt1 = t->tt[0];
	tt2 = t->tt[1] + dt_s / UMB_DAY_S;
	/* keep the second part small so precision is not lost over long runs */
	w = floor(tt2);
	tt1 += w;
	tt2 -= w;
	return umb_time_from_tt(tt1, tt2, t->dut1_s, t, err);
}

enum umb_status umb_time_to_utc(const struct umb_time *t, struct umb_utc_cal *cal,
				struct umb_err *err)
{
	int y, m, d, ihmsf[4];

	if (!t || !cal)
		return umb_err_set(err, UMB_ERR_INVALID, "time: NULL argument");
	if (eraD2dtf("UTC", 9, t->utc[0], t->utc[1], &y, &m, &d, ihmsf) < 0)
		return umb_err_set(err, UMB_ERR_RANGE, "time: UTC date outside ERFA's range");
	cal->year = y;
	cal->month = m;
	cal->day = d;
	cal->hour = ihmsf[0];
	cal->minute = ihmsf[1];
	cal->second = ihmsf[2] + 1e-9 * ihmsf[3];
	return UMB_OK;
}

enum umb_status umb_time_doy(const struct umb_time *t, int *doy, double *sec_of_day,
			     struct umb_err *err)
{
	struct umb_utc_cal c;
	double a0, a1, b0, b1;
	enum umb_status s = umb_time_to_utc(t, &c, err);

	if (s)
		return s;
	if (eraCal2jd(c.year, c.month, c.day, &a0, &a1) || eraCal2jd(c.year, 1, 1, &b0, &b1))
		return umb_err_set(err, UMB_ERR_RANGE, "time: date outside the calendar range");
	if (doy)
		*doy = (int)lround((a0 + a1) - (b0 + b1)) + 1;
	if (sec_of_day)
		*sec_of_day = 3600.0 * c.hour + 60.0 * c.minute + c.second;
	return UMB_OK;
}

enum umb_status umb_time_decimal_year(const struct umb_time *t, double *year,
				      struct umb_err *err)
{
	struct umb_utc_cal c;
	double a0, a1, b0, b1;
	enum umb_status s = umb_time_to_utc(t, &c, err);

	if (s)
		return s;
	if (eraCal2jd(c.year, 1, 1, &a0, &a1) || eraCal2jd(c.year + 1, 1, 1, &b0, &b1))
		return umb_err_set(err, UMB_ERR_RANGE, "time: date outside the calendar range");
	/* elapsed UTC days of the year from the MJDs (a1, b1 are MJDs at 0h) */
	double elapsed = (t->utc[0] - UMB_MJD_OFFSET - a1) + t->utc[1];
	*year = c.year + elapsed / (b1 - a1);
	return UMB_OK;
}

enum umb_status umb_time_tai_utc(int year, int month, int day, double fraction_of_day,
				 double *tai_utc_s, struct umb_err *err)
{
	double dat;
	int s;

	if (!tai_utc_s || !isfinite(fraction_of_day))
		return umb_err_set(err, UMB_ERR_INVALID, "time: bad argument to tai_utc");
	s = eraDat(year, month, day, fraction_of_day, &dat);
	if (s < 0)
		return umb_err_set(err, UMB_ERR_RANGE, "time: %04d-%02d-%02d: %s", year, month,
				   day, s == -4 ? "fraction of day out of range" : cal_err_text(s));
	*tai_utc_s = dat;
	return UMB_OK;
}

enum umb_status umb_mjd_from_cal(int year, int month, int day, double *mjd,
				 struct umb_err *err)
{
	double d0, d1;
	int s = eraCal2jd(year, month, day, &d0, &d1);

	if (!mjd)
		return umb_err_set(err, UMB_ERR_INVALID, "time: NULL argument");
	if (s)
		return umb_err_set(err, UMB_ERR_RANGE, "time: %04d-%02d-%02d: %s", year, month,
				   day, cal_err_text(s));
	*mjd = d1;
	return UMB_OK;
}

enum umb_status umb_mjd_to_cal(double mjd, int *year, int *month, int *day, double *fd,
			       struct umb_err *err)
{
	int y, m, d;
	double f;

	if (!isfinite(mjd))
		return umb_err_set(err, UMB_ERR_INVALID, "time: MJD is not finite");
	if (eraJd2cal(UMB_MJD_OFFSET, mjd, &y, &m, &d, &f))
		return umb_err_set(err, UMB_ERR_RANGE, "time: MJD %g outside the calendar range",
				   mjd);
	if (year) *year = y;
	if (month) *month = m;
	if (day) *day = d;
	if (fd) *fd = f;
	return UMB_OK;
}

double umb_time_gmst06(const struct umb_time *t)
{
	return eraGmst06(t->ut1[0], t->ut1[1], t->tt[0], t->tt[1]);
}

double umb_time_gmst82(const struct umb_time *t)
{
	return eraGmst82(t->ut1[0], t->ut1[1]);
}

double umb_time_era(const struct umb_time *t)
{
	return eraEra00(t->ut1[0], t->ut1[1]);
}

double umb_time_tt_centuries(const struct umb_time *t)
{
	return ((t->tt[0] - UMB_JD_J2000) + t->tt[1]) / 36525.0;
}
