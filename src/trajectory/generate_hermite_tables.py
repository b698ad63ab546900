#!/usr/bin/env python3
"""Generates the exact rational tables of hermite_tables.hpp (run: python3 this > tables).

For a piece of degree 2k-1 on s in [0, 1] with Hermite data y = (q^(r)(0), q^(r)(1)), r < k:
N maps y to monomial coefficients, A maps y to the shifted-Legendre coefficients of q^(k),
H = A^T diag(1/(2l+1)) A is the cost matrix (checked against the monomial Gram matrix), and
B maps monomial to shifted-Legendre coefficients.
"""
from fractions import Fraction as F
import math
def ff(j,r):
    f=1
    for m in range(j-r+1,j+1): f*=m
    return f
def inv(A):
    n=len(A); M=[row[:]+[F(int(i==j)) for j in range(n)] for i,row in enumerate(A)]
    for c in range(n):
        p=next(r for r in range(c,n) if M[r][c]!=0); M[c],M[p]=M[p],M[c]
        pv=M[c][c]; M[c]=[x/pv for x in M[c]]
        for r in range(n):
            if r!=c and M[r][c]!=0:
                f=M[r][c]; M[r]=[a-f*b for a,b in zip(M[r],M[c])]
    return [row[n:] for row in M]
# shifted legendre coefficients P~_l(s) = sum_m L[l][m] s^m
def legendre(l):
    return [F((-1)**(l+m)*math.comb(l,m)*math.comb(l+m,m)) for m in range(l+1)]
print("// generated")
for k in (2,3,4):
    n=2*k
    M=[[F(0)]*n for _ in range(n)]
    for r in range(k):
        for m in range(n):
            M[r][m]=F(ff(m,r)) if m==r else F(0)
            M[k+r][m]=F(ff(m,r)) if m>=r else F(0)
    N=inv(M)
    def fmt(x):
        return (str(x.numerator)+".0") if x.denominator==1 else "%d.0 / %d.0"%(x.numerator,x.denominator)
    print("template <> struct Tables<%d> {"%k)
    Lm=[[F(0)]*k for _ in range(k)]
    for l in range(k):
        for p,v in enumerate(legendre(l)): Lm[l][p]=v
    LT=[[Lm[l][p] for l in range(k)] for p in range(k)]
    B=inv(LT)
    mono=[[N[p+k][e]*ff(p+k,k) for e in range(n)] for p in range(k)]
    A=[[sum(B[l][p]*mono[p][e] for p in range(k)) for e in range(n)] for l in range(k)]
    H=[[sum(A[l][e]*A[l][f]/(2*l+1) for l in range(k)) for f in range(n)] for e in range(n)]
    Q=[[F(ff(a,k)*ff(b,k),a+b-2*k+1) if a>=k and b>=k else F(0) for b in range(n)] for a in range(n)]
    assert H==[[sum(N[a][e]*Q[a][b]*N[b][f] for a in range(n) for b in range(n)) for f in range(n)] for e in range(n)]
    print("  // [H]_ef: cost of a unit-duration piece, int_0^1 (q^(k))^2 = y^T H y, y = (q^(r)(0), q^(r)(1)).")
    print("  static constexpr double H[%d][%d] = {"%(n,n) + ", ".join("{"+", ".join(fmt(x) for x in r)+"}" for r in H)+"};")
    print("  // [N]_me: normalised monomial coefficient c_m = sum_e N_me y_e (Hermite inverse).")
    print("  static constexpr double N[%d][%d] = {"%(n,n) + ", ".join("{"+", ".join(fmt(x) for x in r)+"}" for r in N)+"};")
    print("  // [A]_le: shifted-Legendre coefficient l of q^(k); int_0^1 (q^(k))^2 = sum_l (A y)_l^2 / (2l + 1).")
    print("  static constexpr double A[%d][%d] = {"%(k,n) + ", ".join("{"+", ".join(fmt(x) for x in r)+"}" for r in A)+"};")
    # B maps q^(k) monomial coeffs (d_p = c_{p+k} ff(p+k,k)) to legendre coefficients
    print("  // [B]_lp: shifted-Legendre coefficient l of the monomial s^p (p < k).")
    print("  static constexpr double B[%d][%d] = {"%(k,k) + ", ".join("{"+", ".join(fmt(x) for x in r)+"}" for r in B)+"};")
    print("};")
