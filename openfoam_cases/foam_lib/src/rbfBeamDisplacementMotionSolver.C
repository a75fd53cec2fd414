/*---------------------------------------------------------------------------*\
    peh-acc: rbfBeamDisplacement, see the header.
\*---------------------------------------------------------------------------*/

#include "rbfBeamDisplacementMotionSolver.H"
#include "addToRunTimeSelectionTable.H"
#include "boundBox.H"
#include "HashSet.H"

#include <algorithm>

namespace Foam
{
    defineTypeNameAndDebug(rbfBeamDisplacementMotionSolver, 0);
    addToRunTimeSelectionTable
    (
        motionSolver,
        rbfBeamDisplacementMotionSolver,
        dictionary
    );
    addToRunTimeSelectionTable
    (
        displacementMotionSolver,
        rbfBeamDisplacementMotionSolver,
        displacement
    );
}


Foam::scalar Foam::rbfBeamDisplacementMotionSolver::phi(const scalar r)
{
    return r > VSMALL ? r*r*Foam::log(r) : 0;
}


namespace
{
    // The mesh points of the named patches
    Foam::labelList patchPoints
    (
        const Foam::polyMesh& mesh,
        const Foam::wordList& names,
        const Foam::word& key
    )
    {
        using namespace Foam;
        DynamicList<label> out;
        for (const word& name : names)
        {
            const label id = mesh.boundaryMesh().findPatchID(name);
            if (id < 0)
            {
                FatalErrorInFunction
                    << key << ": no patch " << name << " in the mesh; patches are "
                    << mesh.boundaryMesh().names() << exit(FatalError);
            }
            out.append(mesh.boundaryMesh()[id].meshPoints());
        }
        return labelList(std::move(out));
    }
}


void Foam::rbfBeamDisplacementMotionSolver::selectControls
(
    const dictionary& coeffs
)
{
    const Vector<label>& D = mesh().geometricD();
    label iz = -1, found = 0;
    for (direction d = 0; d < vector::nComponents; ++d)
    {
        if (D[d] < 0) { iz = d; }
        else if (found++ == 0) { ia_ = d; }
        else { ib_ = d; }
    }
    if (iz < 0 || found != 2)
    {
        FatalErrorInFunction
            << "rbfBeamDisplacement: a 2-D case is needed (one empty direction); "
            << "this mesh solves " << mesh().solutionD() << exit(FatalError);
    }
    const boundBox bb(points0(), true);
    const scalar zMid = 0.5*(bb.min()[iz] + bb.max()[iz]);

    const labelList moving
    (
        patchPoints(mesh(), coeffs.get<wordList>("movingPatches"), "movingPatches")
    );
    const labelList fixed
    (
        patchPoints(mesh(), coeffs.get<wordList>("fixedPatches"), "fixedPatches")
    );
    stride_ = coeffs.lookupOrDefault<label>("fixedStride", 2);
    if (stride_ < 1)
    {
        FatalErrorInFunction
            << "fixedStride: " << stride_ << ": at least 1" << exit(FatalError);
    }

    // one plane of the 2-D mesh; moving points first (a point on both moves)
    labelHashSet seen;
    DynamicList<label> controls;
    for (const label p : moving)
    {
        if (points0()[p][iz] < zMid && seen.insert(p)) { controls.append(p); }
    }
    nMoving_ = controls.size();
    // every fixed point here; which of them count is decided over all ranks (factorise),
    // so that the interpolation does not depend on the decomposition
    for (const label p : fixed)
    {
        if (points0()[p][iz] < zMid && seen.insert(p)) { controls.append(p); }
    }
    controlPoints_.transfer(controls);
    valuedPoints_ = moving;
    valuedPoints_.append(fixed);
}


void Foam::rbfBeamDisplacementMotionSolver::factorise()
{
    // every rank's control points, in rank order, the same on every rank
    List<pointField> all(Pstream::nProcs());
    all[Pstream::myProcNo()] = pointField(points0(), controlPoints_);
    Pstream::gatherList(all);
    Pstream::scatterList(all);
    labelList movingOf(Pstream::nProcs(), 0);
    movingOf[Pstream::myProcNo()] = nMoving_;
    Pstream::gatherList(movingOf);
    Pstream::scatterList(movingOf);
    rankSizes_.setSize(all.size());
    DynamicList<point> unique;
    DynamicList<bool> moves;
    forAll(all, proci)
    {
        rankSizes_[proci] = all[proci].size();
        forAll(all[proci], i)
        {
            unique.append(all[proci][i]);
            moves.append(i < movingOf[proci]);
        }
    }

    const boundBox bb(unique, false);
    centre_ = bb.centre();
    scale_ = max(bb.mag(), SMALL);
    const label n = unique.size();
    if (n < 4)
    {
        FatalErrorInFunction
            << "rbfBeamDisplacement: " << n << " control points; the moving and "
            << "fixed patches hold too few points" << exit(FatalError);
    }

    auto ab = [this](const point& p)
    {
        return Vector2D<scalar>
        (
            (p[ia_] - centre_[ia_])/scale_, (p[ib_] - centre_[ib_])/scale_
        );
    };

    // An unused control point gets the identity row and a zero basis column (its weight
    // does nothing): a repeat would make the matrix singular
    lu_.setSize(n + 3);
    lu_ = Zero;
    List<Vector2D<scalar>> c(n);
    forAll(c, i) { c[i] = ab(unique[i]); }
    // Unused control points: a repeat of an earlier one (a point on two ranks), and the
    // fixed points between every fixedStride-th in the order of their coordinates
    unused_.setSize(n, false);
    for (label i = 0; i < n; ++i)
    {
        for (label j = 0; j < i && !unused_[i]; ++j)
        {
            unused_[i] = !unused_[j] && mag(c[i] - c[j]) < 1e-9;
        }
    }
    DynamicList<label> fixedOnes;
    for (label i = 0; i < n; ++i)
    {
        if (!moves[i] && !unused_[i]) { fixedOnes.append(i); }
    }
    std::sort
    (
        fixedOnes.begin(), fixedOnes.end(),
        [&c](label i, label j)
        {
            return c[i].x() < c[j].x() || (c[i].x() == c[j].x() && c[i].y() < c[j].y());
        }
    );
    forAll(fixedOnes, k)
    {
        if (k % stride_ != 0) { unused_[fixedOnes[k]] = true; }
    }
    for (label i = 0; i < n; ++i)
    {
        if (unused_[i])
        {
            lu_(i, i) = 1;
            continue;
        }
        for (label j = 0; j < n; ++j)
        {
            if (!unused_[j]) { lu_(i, j) = phi(mag(c[i] - c[j])); }
        }
        lu_(i, n) = lu_(n, i) = 1;
        lu_(i, n + 1) = lu_(n + 1, i) = c[i].x();
        lu_(i, n + 2) = lu_(n + 2, i) = c[i].y();
    }
    pivots_.setSize(n + 3);
    LUDecompose(lu_, pivots_);

    const pointField& p0 = points0();
    basis_.setSize(p0.size(), n + 3);
    forAll(p0, pi)
    {
        const Vector2D<scalar> x(ab(p0[pi]));
        for (label j = 0; j < n; ++j)
        {
            basis_(pi, j) = unused_[j] ? 0 : phi(mag(x - c[j]));
        }
        basis_(pi, n) = 1;
        basis_(pi, n + 1) = x.x();
        basis_(pi, n + 2) = x.y();
    }
    label used = 0;
    for (const bool u : unused_) { if (!u) { ++used; } }
    Info<< "rbfBeamDisplacement: " << used << " control points, basis of "
        << p0.size() << " points" << endl;
}


Foam::rbfBeamDisplacementMotionSolver::rbfBeamDisplacementMotionSolver
(
    const polyMesh& mesh,
    const IOdictionary& dict
)
:
    displacementMotionSolver(mesh, dict, typeName)
{
    initialise();
}


Foam::rbfBeamDisplacementMotionSolver::rbfBeamDisplacementMotionSolver
(
    const polyMesh& mesh,
    const IOdictionary& dict,
    const pointVectorField& pointDisplacement,
    const pointIOField& points0
)
:
    displacementMotionSolver(mesh, dict, pointDisplacement, points0, typeName)
{
    initialise();
}


void Foam::rbfBeamDisplacementMotionSolver::initialise()
{
    selectControls(coeffDict());
    factorise();
    makeResidualField();
}


void Foam::rbfBeamDisplacementMotionSolver::makeResidualField()
{
    if (isA<fvMesh>(mesh()))
    {
        const fvMesh& fm = refCast<const fvMesh>(mesh());
        residualField_.reset
        (
            new volScalarField
            (
                IOobject
                (
                    "rbfMotion", fm.time().timeName(), fm,
                    IOobject::NO_READ, IOobject::NO_WRITE
                ),
                fm,
                dimensionedScalar(dimless, Zero)
            )
        );
    }
}


void Foam::rbfBeamDisplacementMotionSolver::recordChange
(
    const List<vector>& controls
)
{
    scalar change = 1, size = 0;
    if (lastControls_.size() == controls.size())
    {
        change = 0;
        forAll(controls, i)
        {
            change = max(change, mag(controls[i] - lastControls_[i]));
            size = max(size, mag(controls[i]));
        }
        change /= max(size, SMALL);
    }
    lastControls_ = controls;
    if (residualField_.valid())
    {
        refCast<const fvMesh>(mesh()).data::setSolverPerformance
        (
            "rbfMotion",
            SolverPerformance<scalar>("rbf", "rbfMotion", change, change, 0, true)
        );
    }
}


void Foam::rbfBeamDisplacementMotionSolver::solve()
{
    // The patches' conditions once a solve (a lumped point condition exchanges
    // with the structure here), their values into the field
    pointDisplacement_.boundaryFieldRef().updateCoeffs();
    pointDisplacement_.correctBoundaryConditions();
    vectorField& disp = pointDisplacement_.primitiveFieldRef();

    List<vectorField> all(Pstream::nProcs());
    all[Pstream::myProcNo()] = vectorField(disp, controlPoints_);
    Pstream::gatherList(all);
    Pstream::scatterList(all);
    const label n = lu_.m() - 3;
    List<vector> w(n + 3, Zero);
    label k = 0;
    for (const vectorField& part : all)
    {
        for (const vector& d : part) { w[k++] = d; }
    }
    recordChange(SubList<vector>(w, n));
    LUBacksubstitute(lu_, pivots_, w);

    // every point but those of the patches with their own values
    const vectorField kept(disp, valuedPoints_);
    forAll(disp, pi)
    {
        vector d(Zero);
        for (label j = 0; j < n + 3; ++j)
        {
            d += basis_(pi, j)*w[j];
        }
        disp[pi] = d;
    }
    forAll(valuedPoints_, i)
    {
        disp[valuedPoints_[i]] = kept[i];
    }
}


Foam::tmp<Foam::pointField>
Foam::rbfBeamDisplacementMotionSolver::curPoints() const
{
    tmp<pointField> tcur(points0() + pointDisplacement_.primitiveField());
    twoDCorrectPoints(tcur.ref());
    return tcur;
}
