/* The modal assurance criterion between two sets of real shapes at the same sensors, the
 * pairing it suggests, and the auto-MAC that says whether the sensors can tell the shapes
 * of one set apart. Plain arrays: shape k of a set of n-component shapes at S + k n. */
#ifndef SIG_MAC_H
#define SIG_MAC_H

/* (a.b)^2 / (a.a b.b); 0 when either is zero. */
double sig_mac_real(const double *a, const double *b, int n);
/* M[i * nb + j] = MAC(A_i, B_j). */
void sig_mac_matrix(const double *A, int na, const double *B, int nb, int n, double *M);
/* Pairs greedily by the largest MAC left (each of A and B used once): pair[i] the index in
 * B of A_i's partner, -1 when none (more A than B, or its MAC is below min_mac). Returns
 * the number of pairs. */
int sig_mac_pair(const double *M, int na, int nb, double min_mac, int *pair);
/* The least MAC of a pair of shapes taken for one mode (identified against FE, measured
 * against FE): below it the sensors do not see the same motion. */
#define SIG_MAC_PAIR_MIN 0.5
/* The largest MAC between two different shapes of B (the auto-MAC), and which; 0 (i = j = -1)
 * when nb < 2. */
double sig_mac_auto_max(const double *B, int nb, int n, int *i, int *j);
#endif
