# Input generators shared by the bench scripts (first_answer.sh,
# process_query_times.sh): sourced, each writes CSV or OBJ to stdout with
# awk's seeded rand(), so a seed gives the same file on every run.

# segments2d N SEED LENGTH [centred]: N segments of LENGTH in the unit
# square at uniform angles, from a uniform point (centred: about it).
segments2d() {
  awk -v n="$1" -v seed="$2" -v l="$3" -v centred="${4:-}" 'BEGIN { srand(seed); for (k = 0; k < n; ++k) {
       x = rand(); y = rand(); a = 6.2831853 * rand();
       if (centred != "") printf "%.6f,%.6f,%.6f,%.6f\n", x - l / 2 * cos(a), y - l / 2 * sin(a), x + l / 2 * cos(a), y + l / 2 * sin(a);
       else printf "%.6f,%.6f,%.6f,%.6f\n", x, y, x + l * cos(a), y + l * sin(a) } }'
}

# segments3d N SEED LENGTH: N segments of LENGTH from uniform points of the
# unit cube, directions uniform on the sphere.
segments3d() {
  awk -v n="$1" -v seed="$2" -v l="$3" 'BEGIN { srand(seed); for (k = 0; k < n; ++k) {
       x = rand(); y = rand(); z = rand(); u = 2 * rand() - 1; p = 6.2831853 * rand(); s = sqrt(1 - u * u);
       printf "%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", x, y, z, x + l * s * cos(p), y + l * s * sin(p), z + l * u } }'
}

# uv_sphere SLICES STACKS: a UV sphere centred at (0.5, 0.5, 0.5), radius
# 0.35, as OBJ (SLICES x (2 STACKS - 2) triangles).
uv_sphere() {
  awk -v S="$1" -v T="$2" 'BEGIN { pi = 3.14159265358979;
       for (i = 0; i <= T; ++i) for (j = 0; j < S; ++j) { th = pi * i / T; ph = 2 * pi * j / S;
         printf "v %.6f %.6f %.6f\n", 0.5 + 0.35 * sin(th) * cos(ph), 0.5 + 0.35 * sin(th) * sin(ph), 0.5 + 0.35 * cos(th) }
       for (i = 0; i < T; ++i) for (j = 0; j < S; ++j) { a = i * S + j + 1; b = i * S + (j + 1) % S + 1; c = a + S; d = b + S;
         if (i > 0) printf "f %d %d %d\n", a, b, d; if (i < T - 1) printf "f %d %d %d\n", a, d, c } }'
}
