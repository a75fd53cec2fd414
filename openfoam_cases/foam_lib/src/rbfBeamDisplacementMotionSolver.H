/*---------------------------------------------------------------------------*\
    peh-acc: a mesh motion for large beam rotations.

    rbfBeamDisplacement: the displacement of every mesh point interpolated by
    thin-plate-spline radial basis functions (phi(r) = r^2 log r, with a linear
    polynomial, in the plane of a 2-D case) from control points: the points of
    the moving patches (their displacement is what the patches' own conditions
    give, e.g. lumpedPointDisplacement) and the points of the fixed patches
    (zero displacement). The control points sit where they are at rest, so the
    interpolation matrix is factorised once; a solve is one back-substitution
    and one product with the stored basis at every point.

    constant/dynamicMeshDict:

        solver          rbfBeamDisplacement;
        rbfBeamDisplacementCoeffs
        {
            movingPatches   (flapTop flapBottom);
            fixedPatches    (inlet outlet top bottom);
            fixedStride     2;      // every second fixed point a control point
        }

    The boundary points themselves keep their conditions' values. Serial and
    parallel (the control points are gathered on every rank). PIMPLE's
    residualControl may name rbfMotion: the relative change of the control
    displacements since the previous solve.
\*---------------------------------------------------------------------------*/

#ifndef rbfBeamDisplacementMotionSolver_H
#define rbfBeamDisplacementMotionSolver_H

#include "displacementMotionSolver.H"
#include "scalarMatrices.H"
#include "volFields.H"

namespace Foam
{

class rbfBeamDisplacementMotionSolver
:
    public displacementMotionSolver
{
    //- Local point labels of this rank's control points, and whether each moves
    labelList controlPoints_;

    //- Points of the moving and fixed patches: they keep their conditions' values
    labelList valuedPoints_;

    //- Sizes of every rank's control lists (the gathered order)
    labelList rankSizes_;

    //- Control points left out: repeats of an earlier one (a point on two ranks) and
    //  the fixed points between every fixedStride-th (their rows are the identity)
    boolList unused_;

    //- Moving control points of this rank (they come first in controlPoints_)
    label nMoving_ = 0;

    //- Every how many fixed points one is a control point
    label stride_ = 2;

    //- In-plane directions (the 2-D case's two solved directions)
    label ia_ = 0, ib_ = 1;

    //- Centre and length scale of the control points (conditioning)
    vector centre_ = Zero;
    scalar scale_ = 1;

    //- LU-factorised interpolation matrix (n + 3) and its pivots
    scalarSquareMatrix lu_;
    labelList pivots_;

    //- Basis at every local point: (nPoints, n + 3)
    scalarRectangularMatrix basis_;

    //- The control displacements of the last solve
    List<vector> lastControls_;

    //- A field named for PIMPLE's residualControl (rbfMotion): each solve records
    //  the change of the control displacements since the last solve as its
    //  residual, so that, as with a Laplacian's cellDisplacement, a step can end
    //  only once the interface is held still
    autoPtr<volScalarField> residualField_;

    static scalar phi(scalar r);

    void selectControls(const dictionary& coeffs);
    void factorise();
    void recordChange(const List<vector>& controls);
    void makeResidualField();

    //- What both constructors do: controls, factorisation, residual field
    void initialise();

public:

    TypeName("rbfBeamDisplacement");

    rbfBeamDisplacementMotionSolver(const polyMesh&, const IOdictionary&);

    rbfBeamDisplacementMotionSolver
    (
        const polyMesh&,
        const IOdictionary&,
        const pointVectorField& pointDisplacement,
        const pointIOField& points0
    );

    virtual ~rbfBeamDisplacementMotionSolver() = default;

    virtual tmp<pointField> curPoints() const;

    virtual void solve();
};

} // End namespace Foam

#endif
