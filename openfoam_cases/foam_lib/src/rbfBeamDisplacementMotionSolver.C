/*---------------------------------------------------------------------------*\
    peh-acc: rbfBeamDisplacement, see the header.
\*---------------------------------------------------------------------------*/

#include "rbfBeamDisplacementMotionSolver.H"
#include "addToRunTimeSelectionTable.H"
#include "boundBox.H"
#include "HashSet.H"
#include "Map.H"
#include "lumpedPointIOMovement.H"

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
    // The indices of the named patches; a name the mesh does not have is fatal
    Foam::labelList patchIDs
    (
        const Foam::polyMesh& mesh,
        const Foam::wordList& names,
        const Foam::word& key
    )
    {
        using namespace Foam;
        labelList out(names.size());
        forAll(names, i)
        {
            out[i] = mesh.boundaryMesh().findPatchID(names[i]);
            if (out[i] < 0)
            {
                FatalErrorInFunction
                    << key << ": no patch " << names[i] << " in the mesh; patches are "
                    << mesh.boundaryMesh().names() << exit(FatalError);
            }
        }
        return out;
    }
}


Foam::label Foam::rbfBeamDisplacementMotionSolver::normalComponent
(
    const label patchi
) const
{
    const polyPatch& pp = mesh().boundaryMesh()[patchi];
    // which in-plane component each face's normal lies along (-1: no face here)
    label which = -1;
    bool straight = true;
    for (const vector& n : pp.faceNormals())
    {
        const label c = mag(n[ia_]) > mag(n[ib_]) ? 0 : 1;
        straight = straight && (which < 0 || c == which)
            && mag(n[c == 0 ? ib_ : ia_]) < 1e-6;
        which = c;
    }
    // the same answer on every rank (a rank may hold none of the patch's faces)
    label lo = which < 0 ? labelMax : which;
    label hi = which;
    reduce(straight, andOp<bool>());
    reduce(lo, minOp<label>());
    reduce(hi, maxOp<label>());
    if (!straight || lo == labelMax || lo != hi)
    {
        FatalErrorInFunction
            << "slidingPatches: " << pp.name() << " is not a straight wall normal to "
            << "one of the in-plane axes; name it in fixedPatches" << exit(FatalError);
    }
    return lo;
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

    const labelList fixedIDs
    (
        patchIDs(mesh(), coeffs.get<wordList>("fixedPatches"), "fixedPatches")
    );
    DynamicList<label> moving;
    for
    (
        const label id
      : patchIDs(mesh(), coeffs.get<wordList>("movingPatches"), "movingPatches")
    )
    {
        moving.append(mesh().boundaryMesh()[id].meshPoints());
    }
    stride_ = coeffs.lookupOrDefault<label>("fixedStride", 2);
    if (stride_ < 1)
    {
        FatalErrorInFunction
            << "fixedStride: " << stride_ << ": at least 1" << exit(FatalError);
    }

    // one plane of the 2-D mesh; moving points first. What a point holds is the
    // union over its patches (a corner of two sliding walls holds both)
    Map<label> index;
    DynamicList<label> controls, holds, groups;
    auto take = [&](const label p, const label bits, const label group)
    {
        if (points0()[p][iz] >= zMid) { return; }
        const auto iter = index.cfind(p);
        if (iter.found())
        {
            holds[*iter] |= bits;
            return;
        }
        index.insert(p, controls.size());
        controls.append(p);
        holds.append(bits);
        groups.append(group);
    };
    for (const label p : moving) { take(p, 3, -1); }
    nMoving_ = controls.size();
    // every fixed and sliding point here; which of them count is decided over all
    // ranks (factorise), so that the interpolation does not depend on the decomposition
    DynamicList<label> valued(moving);
    for (const label id : fixedIDs)
    {
        for (const label p : mesh().boundaryMesh()[id].meshPoints())
        {
            take(p, 3, id);
            valued.append(p);
        }
    }
    valuedPoints_.transfer(valued);

    DynamicList<label> sliding, slidingHolds;
    for
    (
        const label id
      : patchIDs
        (
            mesh(),
            coeffs.lookupOrDefault<wordList>("slidingPatches", wordList()),
            "slidingPatches"
        )
    )
    {
        const label c = normalComponent(id);
        for (const label p : mesh().boundaryMesh()[id].meshPoints())
        {
            take(p, 1 << c, id);
            sliding.append(p);
            slidingHolds.append(c);
        }
    }
    controlPoints_.transfer(controls);
    holds_.transfer(holds);
    groupOf_.transfer(groups);
    slidingPoints_.transfer(sliding);
    slidingHolds_.transfer(slidingHolds);

    layer_ = coeffs.lookupOrDefault<scalar>("layerDistance", 0);
    if (layer_ < 0)
    {
        FatalErrorInFunction
            << "layerDistance: " << layer_ << ": at least 0 (0: no rotation layer)"
            << exit(FatalError);
    }
    if (layer_ > 0)
    {
        layerNormal_ = coeffs.get<vector>("layerNormal");
        layerNormal_[iz] = 0;
        if (mag(layerNormal_) < SMALL)
        {
            FatalErrorInFunction
                << "layerNormal: " << coeffs.get<vector>("layerNormal")
                << ": needs a component in the plane of the 2-D case"
                << exit(FatalError);
        }
        layerNormal_ /= mag(layerNormal_);
    }
}


void Foam::rbfBeamDisplacementMotionSolver::factorise()
{
    // every rank's control points, in rank order, the same on every rank
    List<pointField> all(Pstream::nProcs());
    all[Pstream::myProcNo()] = pointField(points0(), controlPoints_);
    Pstream::gatherList(all);
    Pstream::scatterList(all);
    List<labelList> holdsOf(Pstream::nProcs()), groupsOf(Pstream::nProcs());
    holdsOf[Pstream::myProcNo()] = holds_;
    groupsOf[Pstream::myProcNo()] = groupOf_;
    Pstream::gatherList(holdsOf);
    Pstream::scatterList(holdsOf);
    Pstream::gatherList(groupsOf);
    Pstream::scatterList(groupsOf);
    labelList movingOf(Pstream::nProcs(), 0);
    movingOf[Pstream::myProcNo()] = nMoving_;
    Pstream::gatherList(movingOf);
    Pstream::scatterList(movingOf);
    rankSizes_.setSize(all.size());
    DynamicList<point> unique;
    DynamicList<bool> moves;
    DynamicList<label> holds, groups;
    forAll(all, proci)
    {
        rankSizes_[proci] = all[proci].size();
        forAll(all[proci], i)
        {
            unique.append(all[proci][i]);
            moves.append(i < movingOf[proci]);
            holds.append(holdsOf[proci][i]);
            groups.append(groupsOf[proci][i]);
        }
    }
    if (layer_ > 0)
    {
        DynamicList<point> moving, others;
        forAll(unique, i) { (moves[i] ? moving : others).append(unique[i]); }
        makeLayer(moving, others);
        for (const point& p : layer0_)
        {
            unique.append(p);
            moves.append(true);
            holds.append(3);
            groups.append(-1);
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
    List<Vector2D<scalar>> c(n);
    forAll(c, i) { c[i] = ab(unique[i]); }

    // Left out of both systems: a repeat of an earlier point (a point on two ranks),
    // and the points of each fixed or sliding patch between every fixedStride-th in the
    // order of their coordinates. Counted patch by patch: over all patches at once, the
    // two walls of a channel alternate in that order and one of them got no control
    // point at all (its side of the field then moves freely, and a beam deflected
    // towards it can push the cells there through it)
    boolList repeat(n, false);
    for (label i = 0; i < n; ++i)
    {
        for (label j = 0; j < i && !repeat[i]; ++j)
        {
            repeat[i] = !repeat[j] && mag(c[i] - c[j]) < 1e-9;
        }
    }
    DynamicList<label> fixedOnes;
    for (label i = 0; i < n; ++i)
    {
        if (!moves[i] && !repeat[i]) { fixedOnes.append(i); }
    }
    std::sort
    (
        fixedOnes.begin(), fixedOnes.end(),
        [&c, &groups](label i, label j)
        {
            if (groups[i] != groups[j]) { return groups[i] < groups[j]; }
            return c[i].x() < c[j].x() || (c[i].x() == c[j].x() && c[i].y() < c[j].y());
        }
    );
    label k = 0;
    forAll(fixedOnes, m)
    {
        if (m > 0 && groups[fixedOnes[m]] != groups[fixedOnes[m - 1]]) { k = 0; }
        if (k++ % stride_ != 0) { repeat[fixedOnes[m]] = true; }
    }
    boolList inAny(n, false);
    for (label comp = 0; comp < 2; ++comp)
    {
        unused_[comp].setSize(n);
        for (label i = 0; i < n; ++i)
        {
            unused_[comp][i] = repeat[i] || !(holds[i] & (1 << comp));
            inAny[i] = inAny[i] || !unused_[comp][i];
        }
    }

    // An unused control point gets the identity row and a zero weight in its
    // component's system: a repeat would make the matrix singular
    label used[2] = {0, 0};
    for (label comp = 0; comp < 2; ++comp)
    {
        const boolList& out = unused_[comp];
        scalarSquareMatrix& lu = lu_[comp];
        lu.setSize(n + 3);
        lu = Zero;
        for (label i = 0; i < n; ++i)
        {
            if (out[i])
            {
                lu(i, i) = 1;
                continue;
            }
            ++used[comp];
            for (label j = 0; j < n; ++j)
            {
                if (!out[j]) { lu(i, j) = phi(mag(c[i] - c[j])); }
            }
            lu(i, n) = lu(n, i) = 1;
            lu(i, n + 1) = lu(n + 1, i) = c[i].x();
            lu(i, n + 2) = lu(n + 2, i) = c[i].y();
        }
        pivots_[comp].setSize(n + 3);
        LUDecompose(lu, pivots_[comp]);
    }

    const pointField& p0 = points0();
    basis_.setSize(p0.size(), n + 3);
    forAll(p0, pi)
    {
        const Vector2D<scalar> x(ab(p0[pi]));
        for (label j = 0; j < n; ++j)
        {
            basis_(pi, j) = inAny[j] ? phi(mag(x - c[j])) : 0;
        }
        basis_(pi, n) = 1;
        basis_(pi, n + 1) = x.x();
        basis_(pi, n + 2) = x.y();
    }
    Info<< "rbfBeamDisplacement: " << used[0] << " and " << used[1]
        << " control points (the two in-plane components), basis of "
        << p0.size() << " points" << endl;
    // what each fixed or sliding patch holds: every one of them must have some
    Map<label> taken, of;
    for (const label i : fixedOnes)
    {
        of.set(groups[i], of.lookup(groups[i], 0) + 1);
        taken.set(groups[i], taken.lookup(groups[i], 0) + (inAny[i] ? 1 : 0));
    }
    Info<< "rbfBeamDisplacement: control points of the walls:";
    for (const label g : of.sortedToc())
    {
        Info<< " " << mesh().boundaryMesh()[g].name() << " " << taken.lookup(g, 0)
            << "/" << of[g];
    }
    Info<< endl;
}


void Foam::rbfBeamDisplacementMotionSolver::makeLayer
(
    const UList<point>& moving,
    const UList<point>& others
)
{
    // the beam's axis at rest: in the plane, normal to layerNormal
    vector axis(Zero);
    axis[ia_] = -layerNormal_[ib_];
    axis[ib_] = layerNormal_[ia_];
    scalar lo = GREAT, hi = -GREAT;
    for (const point& p : moving)
    {
        lo = min(lo, p & axis);
        hi = max(hi, p & axis);
    }
    const scalar endTol = 1e-6*max(hi - lo, SMALL);
    // a layer point closer than this to a control point would only repeat it
    const scalar tol = 0.25*layer_;
    DynamicList<point> pts;
    auto near = [tol](const point& q, const UList<point>& list)
    {
        for (const point& o : list)
        {
            if (mag(q - o) < tol) { return true; }
        }
        return false;
    };
    auto add = [&](const point& q)
    {
        if (!near(q, others) && !near(q, moving) && !near(q, pts)) { pts.append(q); }
    };
    const vector n(layer_*layerNormal_);
    for (const point& p : moving)
    {
        add(p + n);
        add(p - n);
        // beyond either end of the beam, along its axis
        const scalar a = p & axis;
        for (const scalar end : {lo, hi})
        {
            if (mag(a - end) < endTol)
            {
                const point q(p + (end == hi ? 1 : -1)*layer_*axis);
                add(q);
                add(q + n);
                add(q - n);
            }
        }
    }
    layer0_ = pointField(pts);
    Info<< "rbfBeamDisplacement: a rotation layer of " << layer0_.size()
        << " control points at " << layer_ << " m from the beam" << endl;
}


Foam::tmp<Foam::vectorField>
Foam::rbfBeamDisplacementMotionSolver::layerDisplacement() const
{
    const lumpedPointIOMovement* movement =
        lumpedPointIOMovement::lookupInRegistry(mesh().thisDb());
    if (!movement)
    {
        FatalErrorInFunction
            << "layerDistance: the rotation layer takes its sections' rigid motion from "
            << "a lumpedPointDisplacement condition on the moving patches; there is "
            << "none (set layerDistance 0)" << exit(FatalError);
    }
    return movement->displacePoints(layer0_, identity(layer0_.size()));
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
    const label n = lu_[0].m() - 3;
    List<vector> controls(n, Zero);
    label k = 0;
    for (const vectorField& part : all)
    {
        for (const vector& d : part) { controls[k++] = d; }
    }
    if (layer0_.size())
    {
        // the same on every rank: the lumped state is every rank's
        const tmp<vectorField> layer(layerDisplacement());
        for (const vector& d : layer()) { controls[k++] = d; }
    }
    recordChange(controls);

    // the weights of each in-plane component (an unused point's weight is zero)
    const label dirs[2] = {ia_, ib_};
    FixedList<scalarField, 2> w;
    for (label comp = 0; comp < 2; ++comp)
    {
        w[comp].setSize(n + 3, 0);
        for (label i = 0; i < n; ++i)
        {
            if (!unused_[comp][i]) { w[comp][i] = controls[i][dirs[comp]]; }
        }
        LUBacksubstitute(lu_[comp], pivots_[comp], w[comp]);
    }

    // every point but those of the patches with their own values (a sliding
    // point keeps its normal component and moves along its wall)
    const vectorField kept(disp, valuedPoints_);
    const vectorField keptSliding(disp, slidingPoints_);
    const scalarField& wa = w[0];
    const scalarField& wb = w[1];
    forAll(disp, pi)
    {
        scalar a = 0, b = 0;
        for (label j = 0; j < n + 3; ++j)
        {
            const scalar f = basis_(pi, j);
            a += f*wa[j];
            b += f*wb[j];
        }
        vector d(Zero);
        d[ia_] = a;
        d[ib_] = b;
        disp[pi] = d;
    }
    forAll(slidingPoints_, i)
    {
        const label c = dirs[slidingHolds_[i]];
        disp[slidingPoints_[i]][c] = keptSliding[i][c];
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
