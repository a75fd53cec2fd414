/*---------------------------------------------------------------------------*\
    peh-acc: wall shear stress from a second-order wall gradient.

    secondOrderWallShearStress: the function object wallShearStress computes,
    with the wall-normal derivative of U taken from two cells instead of one.

    OpenFOAM's wallShearStress takes the patch's snGrad, (U_c - U_w)/|d| from
    the first cell alone: first order in the first cell's height. On a layer
    of cells graded away from the wall its error is about half the first
    cell's height over the profile's curvature length; next to the flag the
    oscillating (Stokes) layer is only a few cells thick and the error is
    several percent of the viscous load. Here, for every face of the patches:

      - c1 is the face's own cell, c2 the cell across c1's face opposite the
        wall face (the face of c1 that shares no point with it, as on a hex);
      - n1, n2 are the wall-normal distances of their centres, u1, u2 their
        velocities relative to the wall (the patch value of U: a moving wall);
      - the quadratic u(n) through (0, 0), (n1, u1), (n2, u2) has the wall
        gradient  du/dn = (u1 n2^2 - u2 n1^2) / (n1 n2 (n2 - n1)),
        exact for a parabolic profile, second order otherwise.

    A face whose c1 has no such opposite face (a cell that is no hex), whose
    opposite face is a boundary face (also a processor face: the second cell
    lives on another rank), or whose centres are not in order along the normal
    (0 < 1.5 n1 < n2) takes the first-order gradient, as wallShearStress; the
    faces without a second cell are logged at the start, those that fell back
    at a write time's step then (with log, every write).

    Sign and meaning are wallShearStress's: kinematic (m^2/s^2), the stress
    the wall exerts on the fluid, n_in & (-nuEff dev(twoSymm(grad U))) with
    n_in the normal into the fluid; the force of the fluid on the wall is
    -rho tau A. Of the boundary gradient wallShearStress uses (the cell's
    gradient with its normal part replaced by the wall-normal derivative) only
    that normal derivative changes, so the tangential traction is

        tau = -nuEff (I - n n) & (du/dn + (grad U)_c1 & n)

    where the second term (the tangential derivative of the normal velocity)
    cancels the rigid rotation of a turning wall. The normal part (viscous
    normal stress, which vanishes on a no-slip wall of an incompressible
    fluid; wallShearStress carries a first-order estimate of it) is left out.

    system/controlDict:

        functions
        {
            beamShear
            {
                type        secondOrderWallShearStress;
                libs        ("<our library>");
                patches     (flagTop flagBottom);   // default: all walls
                result      secondOrderWallShearStress; // the field's name
                U           U;                      // optional
                log         false;
            }
        }

    Incompressible flows (the turbulence model's nuEff) only.
\*---------------------------------------------------------------------------*/

#ifndef secondOrderWallShearStress_H
#define secondOrderWallShearStress_H

#include "fvMeshFunctionObject.H"
#include "volFieldsFwd.H"
#include "HashSet.H"

namespace Foam
{
namespace functionObjects
{

class secondOrderWallShearStress
:
    public fvMeshFunctionObject
{
    //- The patches (walls only)
    labelHashSet patchSet_;
    //- Name of the field written
    word resultName_;
    //- Name of the velocity field
    word UName_;
    //- Per patch of patchSet_ (by patch label), per face: c2, or -1 where
    //  there is none (first order). Built on first use, again after a
    //  topology change
    List<labelList> secondCells_;
    //- Faces that took the first-order gradient at the last execute()
    label fallbacks_;

    //- The cell across c1's face opposite the wall face facei, or -1
    label secondCell(const label facei, const label c1) const;

    //- Fill secondCells_ (and say how many faces have no second cell)
    void findSecondCells();

    secondOrderWallShearStress(const secondOrderWallShearStress&) = delete;
    void operator=(const secondOrderWallShearStress&) = delete;

public:

    TypeName("secondOrderWallShearStress");

    secondOrderWallShearStress
    (
        const word& name,
        const Time& runTime,
        const dictionary& dict
    );

    virtual ~secondOrderWallShearStress() = default;

    virtual bool read(const dictionary& dict);

    //- Compute the field (every time step)
    virtual bool execute();

    //- Write the field
    virtual bool write();

    //- A topology change renumbers the cells: find the second cells anew
    virtual void updateMesh(const mapPolyMesh& mpm);
};

} // End namespace functionObjects
} // End namespace Foam

#endif
