/*---------------------------------------------------------------------------*\
    peh-acc: a mesh motion for large beam rotations.

    rbfBeamDisplacement: the displacement of every mesh point interpolated by
    thin-plate-spline radial basis functions (phi(r) = r^2 log r, with a linear
    polynomial, in the plane of a 2-D case) from control points: the points of
    the moving patches (their displacement is what the patches' own conditions
    give, e.g. lumpedPointDisplacement), the points of the fixed patches (zero
    displacement) and of the sliding patches (zero normal displacement). The
    control points sit where they are at rest, so the interpolation matrices
    (one a displacement component) are factorised once; a solve is a
    back-substitution and a product with the stored basis at every point.

    constant/dynamicMeshDict:

        solver          rbfBeamDisplacement;
        rbfBeamDisplacementCoeffs
        {
            movingPatches   (flapTop flapBottom);
            fixedPatches    ();
            slidingPatches  (inlet outlet top bottom);  // optional
            fixedStride     2;      // every second fixed point a control point
            layerDistance   0.005;  // optional: the rotation layer (below)
            layerNormal     (0 1 0);
        }

    A sliding patch is a straight wall normal to one of the two in-plane axes:
    its points hold their normal displacement (zero) and move along the wall
    with the field. Cells next to a wall then follow the flow's side of it
    rather than shear against points held in place.

    With layerDistance d > 0 the beam's rotation is carried into the field, not
    only its displacement: control points at d on either side of every moving
    point (along layerNormal, the beam's normal at rest) and beyond its ends
    take the rigid motion (rotation and translation) of their section, as the
    lumpedPointMovement of the moving patches gives it. Cells near the beam then
    turn with it rather than shear: an interpolation of the surface displacement
    alone shears them by about the local rotation.

    The boundary points themselves keep their conditions' values (a sliding
    point its normal one). Serial and parallel (the control points are gathered
    on every rank). PIMPLE's residualControl may name rbfMotion: the relative
    change of the control displacements since the previous solve.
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
    //- Local point labels of this rank's control points (moving ones first)
    labelList controlPoints_;
    //- Which in-plane components each control point holds: bit 0 the first,
    //  bit 1 the second (3 for moving and fixed points, one bit for sliding)
    labelList holds_;
    //- The patch each control point was taken from (-1: a moving one): the
    //  fixedStride-th points are counted patch by patch
    labelList groupOf_;
    //- Points of the moving and fixed patches: they keep their conditions' values
    labelList valuedPoints_;
    //- Points of the sliding patches and the component each holds (0 or 1)
    labelList slidingPoints_;
    labelList slidingHolds_;
    //- Sizes of every rank's control lists (the gathered order)
    labelList rankSizes_;
    //- Per in-plane component, the control points left out of its system:
    //  repeats of an earlier one (a point on two ranks), the fixed points
    //  between every fixedStride-th, and sliding points free in that component
    //  (their rows are the identity, their weight zero)
    FixedList<boolList, 2> unused_;
    //- Moving control points of this rank (they come first in controlPoints_)
    label nMoving_ = 0;
    //- Every how many fixed points one is a control point
    label stride_ = 2;
    //- In-plane directions (the 2-D case's two solved directions)
    label ia_ = 0, ib_ = 1;
    //- The rotation layer's distance (0: none) and the beam's normal at rest
    scalar layer_ = 0;
    vector layerNormal_ = Zero;
    //- Rest positions of the layer's control points (after the gathered ones)
    pointField layer0_;
    //- Centre and length scale of the control points (conditioning)
    vector centre_ = Zero;
    scalar scale_ = 1;
    //- Per in-plane component: LU-factorised interpolation matrix (n + 3), pivots
    FixedList<scalarSquareMatrix, 2> lu_;
    FixedList<labelList, 2> pivots_;
    //- Basis at every local point: (nPoints, n + 3), shared by the components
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
    //- The in-plane component a straight patch is normal to (0 or 1)
    label normalComponent(label patchi) const;
    //- The layer's control points around the gathered moving points
    void makeLayer(const UList<point>& moving, const UList<point>& others);
    //- The layer points' displacements from the lumped point motion
    tmp<vectorField> layerDisplacement() const;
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
