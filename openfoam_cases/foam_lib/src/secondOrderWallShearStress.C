/*---------------------------------------------------------------------------*\
    peh-acc: wall shear stress from a second-order wall gradient (see the
    header). Modelled on OpenFOAM's wallShearStress function object.
\*---------------------------------------------------------------------------*/

#include "secondOrderWallShearStress.H"
#include "volFields.H"
#include "fvcGrad.H"
#include "incompressibleTurbulenceModel.H"
#include "wallPolyPatch.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace functionObjects
{
    defineTypeNameAndDebug(secondOrderWallShearStress, 0);
    addToRunTimeSelectionTable
    (
        functionObject,
        secondOrderWallShearStress,
        dictionary
    );
}
}


Foam::functionObjects::secondOrderWallShearStress::secondOrderWallShearStress
(
    const word& name,
    const Time& runTime,
    const dictionary& dict
)
:
    fvMeshFunctionObject(name, runTime, dict),
    patchSet_(),
    resultName_(typeName),
    UName_("U"),
    secondCells_(),
    fallbacks_(0)
{
    read(dict);

    volVectorField* tauPtr
    (
        new volVectorField
        (
            IOobject
            (
                resultName_,
                mesh_.time().timeName(),
                mesh_,
                IOobject::NO_READ,
                IOobject::NO_WRITE
            ),
            mesh_,
            dimensionedVector(sqr(dimLength)/sqr(dimTime), Zero)
        )
    );
    mesh_.objectRegistry::store(tauPtr);
}


bool Foam::functionObjects::secondOrderWallShearStress::read
(
    const dictionary& dict
)
{
    fvMeshFunctionObject::read(dict);
    resultName_ = dict.lookupOrDefault<word>("result", typeName);
    UName_ = dict.lookupOrDefault<word>("U", "U");

    // the patches as wallShearStress takes them: the walls named, or all
    const polyBoundaryMesh& pbm = mesh_.boundaryMesh();
    const labelHashSet named
    (
        pbm.patchSet(wordReList(dict.lookupOrDefault("patches", wordReList())))
    );
    patchSet_.clear();
    forAll(pbm, patchi)
    {
        if (named.empty() || named.found(patchi))
        {
            if (isA<wallPolyPatch>(pbm[patchi]))
            {
                patchSet_.insert(patchi);
            }
            else if (!named.empty())
            {
                WarningInFunction
                    << "Requested wall shear stress on non-wall boundary "
                    << "type patch: " << pbm[patchi].name() << endl;
            }
        }
    }
    secondCells_.clear();
    return true;
}


Foam::label Foam::functionObjects::secondOrderWallShearStress::secondCell
(
    const label facei,
    const label c1
) const
{
    // c1's one face sharing no point with the wall face (the opposite face of
    // a hex); none, or more than one, and there is no second cell
    const face& wallFace = mesh_.faces()[facei];
    label opposite = -1;
    for (const label facej : mesh_.cells()[c1])
    {
        if (facej == facei)
        {
            continue;
        }
        bool touches = false;
        for (const label pointi : mesh_.faces()[facej])
        {
            if (wallFace.found(pointi))
            {
                touches = true;
                break;
            }
        }
        if (!touches)
        {
            if (opposite != -1)
            {
                return -1;
            }
            opposite = facej;
        }
    }
    // a boundary face (a processor face too: its cell is on another rank)
    if (opposite == -1 || !mesh_.isInternalFace(opposite))
    {
        return -1;
    }
    const label own = mesh_.faceOwner()[opposite];
    return own == c1 ? mesh_.faceNeighbour()[opposite] : own;
}


void Foam::functionObjects::secondOrderWallShearStress::findSecondCells()
{
    secondCells_.setSize(mesh_.boundaryMesh().size());
    label faces = 0;
    label missing = 0;
    for (const label patchi : patchSet_)
    {
        const polyPatch& pp = mesh_.boundaryMesh()[patchi];
        const labelUList& cells1 = pp.faceCells();
        labelList& cells2 = secondCells_[patchi];
        cells2.setSize(pp.size());
        forAll(pp, i)
        {
            cells2[i] = secondCell(pp.start() + i, cells1[i]);
            missing += (cells2[i] < 0);
        }
        faces += pp.size();
    }
    reduce(faces, sumOp<label>());
    reduce(missing, sumOp<label>());
    Info<< type() << " " << name() << ": " << faces << " wall faces, "
        << missing << " with no second cell (first order there)" << endl;
}


bool Foam::functionObjects::secondOrderWallShearStress::execute()
{
    if (secondCells_.empty())
    {
        findSecondCells();
    }
    const volVectorField& U = lookupObject<volVectorField>(UName_);
    const incompressibleTurbulenceModel& model =
        lookupObject<incompressibleTurbulenceModel>
        (
            turbulenceModel::propertiesName
        );
    volVectorField& tau = lookupObjectRef<volVectorField>(resultName_);

    // the cell gradient wallShearStress's stress is made of (its tangential
    // derivatives are kept, only the wall-normal one is ours)
    const tmp<volTensorField> tgradU(fvc::grad(U));
    const volTensorField& gradU = tgradU();
    const volVectorField& C = mesh_.C();

    fallbacks_ = 0;
    for (const label patchi : patchSet_)
    {
        const fvPatch& pp = mesh_.boundary()[patchi];
        const fvPatchVectorField& Uw = U.boundaryField()[patchi];
        const vectorField snGradU(Uw.snGrad());
        const vectorField nIn(-pp.nf());
        const vectorField& Cf = pp.Cf();
        const scalarField nuEff(model.nuEff(patchi));
        const labelUList& cells1 = pp.faceCells();
        const labelList& cells2 = secondCells_[patchi];
        vectorField& taup = tau.boundaryFieldRef()[patchi];

        forAll(taup, i)
        {
            const vector& n = nIn[i];
            const label c1 = cells1[i];
            const label c2 = cells2[i];

            // first order, as wallShearStress: (U_c1 - U_w)/|d|
            vector dUdn = -snGradU[i];
            bool second = false;
            if (c2 >= 0)
            {
                const scalar n1 = (C[c1] - Cf[i]) & n;
                const scalar n2 = (C[c2] - Cf[i]) & n;
                // the centres in order along the normal, c2 well beyond c1
                // (a uniform layer has n2 = 3 n1)
                if (n1 > 0 && n2 > 1.5*n1)
                {
                    const vector u1(U[c1] - Uw[i]);
                    const vector u2(U[c2] - Uw[i]);
                    // the quadratic through (0, 0), (n1, u1), (n2, u2)
                    dUdn = (u1*sqr(n2) - u2*sqr(n1))/(n1*n2*(n2 - n1));
                    second = true;
                }
            }
            fallbacks_ += !second;

            // wallShearStress's n & (-nuEff dev(twoSymm(grad U))) with our
            // normal derivative, tangential part
            taup[i] = -nuEff[i]*((I - sqr(n)) & (dUdn + (gradU[c1] & n)));
        }
    }
    reduce(fallbacks_, sumOp<label>());
    return true;
}


bool Foam::functionObjects::secondOrderWallShearStress::write()
{
    const volVectorField& tau = lookupObject<volVectorField>(resultName_);

    Log << type() << " " << name() << " write:" << nl
        << "    writing field " << tau.name() << endl;
    // also unasked: faces that fell back at the last step (a cell gone out of
    // order along the normal, or no second cell)
    if (log || fallbacks_ > 0)
    {
        Info<< type() << " " << name() << ": " << fallbacks_
            << " wall faces first order at t = " << mesh_.time().timeName()
            << endl;
    }

    tau.write();

    for (const label patchi : patchSet_)
    {
        const vectorField& taup = tau.boundaryField()[patchi];
        Log << "    min/max(" << mesh_.boundary()[patchi].name() << ") = "
            << gMin(taup) << ", " << gMax(taup) << endl;
    }
    return true;
}


void Foam::functionObjects::secondOrderWallShearStress::updateMesh
(
    const mapPolyMesh& mpm
)
{
    fvMeshFunctionObject::updateMesh(mpm);
    secondCells_.clear();
}
