// Exhaustive/random check: the rewritten weighting equals the original formula.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#define WELS_CLIP3(iX, iY, iZ) ((iX) < (iY) ? (iY) : ((iX) > (iZ) ? (iZ) : (iX)))
#include "functions.inc"  // extracted from the vendored rec_mb.cpp by the script

static uint32_t rng = 12345;
static uint32_t rnd() { rng ^= rng << 13; rng ^= rng >> 17; rng ^= rng << 5; return rng; }

static uint8_t orig_w(int p, int d, int w, int o) {
  int t;
  if (d >= 1) t = ((p * w + (1 << (d - 1))) >> d) + o; else t = p * w + o;
  return WELS_CLIP3(t, 0, 255);
}
static uint8_t orig_bw(int p, int q, int d, int w1, int o1, int w2, int o2) {
  int t = ((p * w1 + q * w2 + (1 << d)) >> (d + 1)) + ((o1 + o2 + 1) >> 1);
  return WELS_CLIP3(t, 0, 255);
}
static const int kSizes[][2] = {{16,16},{16,8},{8,16},{8,8},{8,4},{4,8},{4,4},{2,2},{2,4},{4,2}};
int main() {
  const int S = 40;  // stride wider than any block: pixels outside must stay
  uint8_t buf[S * 20], ref[S * 20], src[S * 20];
  long long n = 0, bad = 0;
  int ws[257 + 8]; int nw = 0;
  for (int w = -128; w <= 128; w++) ws[nw++] = w;
  int extra[] = {-1000, -300, -129, 129, 200, 255, 256, 4000};
  for (int e : extra) ws[nw++] = e;
  // single weights
  for (int d = 0; d <= 7; d++)
    for (int a = 0; a < nw; a++)
      for (int o = -140; o <= 140; o++) {
        int w = ws[a];
        if ((o < -128 || o > 127) && (o % 5)) continue;  // a few out-of-range offsets
        for (int pass = 0; pass < 2; pass++) {
        const int* sz = pass ? kSizes[rnd() % 10] : kSizes[0];
        for (int i = 0; i < S * 20; i++) buf[i] = rnd();
        // make every value 0..255 appear in a 16x16 block
        if (sz[0] == 16 && sz[1] == 16) for (int i = 0; i < 256; i++) buf[(i / 16) * S + (i % 16) + 3] = i;
        memcpy(ref, buf, sizeof buf);
        for (int y = 0; y < sz[1]; y++) for (int x = 0; x < sz[0]; x++) ref[y * S + x + 3] = orig_w(ref[y * S + x + 3], d, w, o);
        WeightPlane(buf + 3, S, sz[0], sz[1], d, w, o);
        n += sz[0] * sz[1];
        if (memcmp(buf, ref, sizeof buf)) { if (bad++ < 5) printf("single mismatch d=%d w=%d o=%d %dx%d\n", d, w, o, sz[0], sz[1]); }
        }
      }
  printf("single: %lld pixels, %lld bad blocks\n", n, bad);
  long long n2 = 0, bad2 = 0;
  for (int d = 0; d <= 7; d++)
    for (int a = 0; a < nw; a++)
      for (int b = 0; b < nw; b++) {
        int w1 = ws[a], w2 = ws[b];
        int o1 = (int)(rnd() % 256) - 128, o2 = (int)(rnd() % 256) - 128;
        if (rnd() % 4 == 0) { o1 = 0; o2 = 0; }
        const int* sz = kSizes[rnd() % 10];
        for (int i = 0; i < S * 20; i++) { buf[i] = rnd(); src[i] = rnd(); }
        int k = rnd() % 4;  // extremes
        if (k == 0) for (int i = 0; i < S * 20; i++) { buf[i] = (rnd() & 1) ? 255 : 0; src[i] = (rnd() & 1) ? 255 : 0; }
        memcpy(ref, buf, sizeof buf);
        for (int y = 0; y < sz[1]; y++) for (int x = 0; x < sz[0]; x++) ref[y * S + x + 1] = orig_bw(ref[y * S + x + 1], src[y * S + x + 1], d, w1, o1, w2, o2);
        BiWeightPlane(buf + 1, src + 1, S, sz[0], sz[1], d, w1, o1, w2, o2);
        n2 += sz[0] * sz[1];
        if (memcmp(buf, ref, sizeof buf)) { if (bad2++ < 5) printf("bi mismatch d=%d w=%d,%d o=%d,%d %dx%d\n", d, w1, w2, o1, o2, sz[0], sz[1]); }
      }
  printf("bi-weight: %lld pixels, %lld bad blocks\n", n2, bad2);
  long long n3 = 0, bad3 = 0;
  for (int r = 0; r < 200000; r++) {
    const int* sz = kSizes[r % 10];
    for (int i = 0; i < S * 20; i++) { buf[i] = rnd(); src[i] = rnd(); }
    memcpy(ref, buf, sizeof buf);
    for (int y = 0; y < sz[1]; y++) for (int x = 0; x < sz[0]; x++) { int t = (ref[y * S + x] + src[y * S + x] + 1) >> 1; ref[y * S + x] = WELS_CLIP3(t, 0, 255); }
    BiAveragePlane(buf, src, S, sz[0], sz[1]);
    n3 += sz[0] * sz[1];
    if (memcmp(buf, ref, sizeof buf)) bad3++;
  }
  printf("average: %lld pixels, %lld bad blocks\n", n3, bad3);
  return (bad || bad2 || bad3) ? 1 : 0;
}
