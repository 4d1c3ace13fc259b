/* A C program that uses evaluators emitted by isocloud, through the C
   interface of docs/c-interface.md:

     ./isocloud compile "x^2+y^2+z^2-1" --name sphere --emit so -o sphere.so --header
     cc -I. examples/consumer/consumer.c ./sphere.so -Wl,-rpath,. -o consumer && ./consumer

   It prints what it computed and exits with status 1 if anything is not as
   the unit sphere requires. */
#include <stdio.h>

#include "sphere.h"

int main(void) {
  int failures = 0;
  const double value = sphere(1, 0, 0);
  double grad[3];
  const double same = sphere_grad(1, 0, 0, grad);
  const isocloud_interval unit = {0, 1};
  const isocloud_interval range = sphere_interval(unit, unit, unit);
  const isocloud_interval tighter = sphere_mvf(unit, unit, unit);
  const double xs[4] = {0, 1, 0, 0.5}, ys[4] = {0, 0, 2, 0.5}, zs[4] = {0, 0, 0, 0.5};
  double out[4];
  sphere_batch(4, xs, ys, zs, out);

  printf("sphere(1,0,0) = %g\n", value);
  printf("sphere_grad(1,0,0) = %g, (%g, %g, %g)\n", same, grad[0], grad[1], grad[2]);
  printf("sphere_interval([0,1]^3) = [%.17g, %.17g]\n", range.lo, range.hi);
  printf("sphere_mvf([0,1]^3) = [%.17g, %.17g]\n", tighter.lo, tighter.hi);
  printf("sphere_batch = %g %g %g %g\n", out[0], out[1], out[2], out[3]);

  failures += value != 0 || same != 0;
  failures += grad[0] != 2 || grad[1] != 0 || grad[2] != 0;
  failures += !(range.lo <= -1 && range.hi >= 2);
  failures += !(tighter.lo <= -1 && tighter.hi >= 2);
  failures += out[0] != -1 || out[1] != 0 || out[2] != 3 || out[3] != -0.25;
  if (failures) printf("FAILED: %d checks\n", failures);
  return failures ? 1 : 0;
}
