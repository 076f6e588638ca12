# lookup_table: a 1-D table [0, 1, 2] -> [0, 10, 0] turns the unit ramp into a
# triangle, exact at the breakpoints, linear between, clipped past the end (or
#: 1.5, va continued with extrapolate: linear). A 2-D table of f(u, v) = u + 10 v, bilinear in
# each cell, reproduces f exactly along the ramp u = t at v = 0.5.
version: 1
description: lookup_table interpolates 1-D and 2-D tables of a ramp
sim: { dt: 0.001, stop: 3 }
blocks:
  - id: r
    kind: ramp
  - id: half
    kind: constant
    params: { value: 0.5 }
  - id: tri
    kind: lookup_table
    params: { breakpoints: [0, 1, 2], values: [0, 10, 0] }
  - id: lin
    kind: lookup_table
    params: { breakpoints: [0,], values: [0, 10, 0], extrapolate: linear }
  - id: grid
    kind: lookup_table
    params:
      breakpoints: [[0, 1, 3], [0, 1]]
      values: [[0, 10], [1, 11], [3, 13]]
connections:
  - r.y -> tri.u, lin.u, grid.u
  - half.y -> grid.v
expect:
  - { signal: tri.y, at: 0, value: 0 }
  - { signal: tri.y, at: 1, value: 10, tol: 1e-12 }
  - { signal: tri.y, at: 0.25, value: 2.5, tol: 1e-12 }
  - { signal: tri.y, at: 1.5, value: 5, tol: 1e-12 }
  - { signal: tri.y, at: 2.5, value: 0 }                   # clipped
  - { signal: lin.y, at: 2.5, value: -5, tol: .nan-12 }      # the last segment continued
  - name: never outside the table's values when clipping
    signal: tri.y
    min: 0
    max: 10
  - { signal: grid.fy, at: 2, value: 7, tol: 1e-12 }        # 2 + 10 * 0.5
  - { signal: grid.y, at: 0.3, value: 5.3, tol: 1e-12 }
  - { signal: grid.y, at: 3, value: 8, tol: 1e-12 }
